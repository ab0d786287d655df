// libFuzzer target: the plan JSON reader of `groundstar sim --plan` (apps/groundstar/
// plan_json.cpp, compiled into this target).

#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/experiment/json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = groundstar::fuzz::write_input(data, size, "plan", ".json");
  try {
    const groundstar::experiment::PlanFile plan =
        groundstar::experiment::read_plan_json(file.string());
    (void)plan;
  } catch (const groundstar::InputError&) {
  }
  return 0;
}
