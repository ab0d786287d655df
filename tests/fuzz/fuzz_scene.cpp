// libFuzzer target: the scene-file parser (worlds::load_scene_file). Bad input must be an
// InputError; anything else (another exception, a crash, a sanitizer report) is a finding.

#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/worlds/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = groundstar::fuzz::write_input(data, size, "scene", ".yaml");
  try {
    const groundstar::worlds::World world = groundstar::worlds::load_scene_file(file);
    (void)world;
  } catch (const groundstar::InputError&) {
  }
  return 0;
}
