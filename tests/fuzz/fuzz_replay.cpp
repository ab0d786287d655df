// libFuzzer target: the replay reader (sim::ReplayReader), header and every frame.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "groundstar/common/error.hpp"
#include "groundstar/sim/replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    groundstar::sim::ReplayReader reader(in, "fuzz.jsonl");
    groundstar::sim::ReplayFrame frame;
    while (reader.next(frame)) {
    }
  } catch (const groundstar::InputError&) {
  }
  return 0;
}
