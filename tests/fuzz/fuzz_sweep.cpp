// libFuzzer target: the sweep-file parser (load_sweep_file: fields, lists, scene entries,
// the cross product and case ids). Bad input must be an InputError; anything else (another
// exception, a crash, a sanitizer report) is a finding.

#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/experiment/sweep.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = groundstar::fuzz::write_input(data, size, "sweep", ".yaml");
  try {
    const groundstar::experiment::SweepSpec spec =
        groundstar::experiment::load_sweep_file(file.string());
    (void)spec;
  } catch (const groundstar::InputError&) {
  }
  return 0;
}
