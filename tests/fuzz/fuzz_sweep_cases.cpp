// libFuzzer target: sweep case expansion. The input's bytes choose the axes of a sweep of
// built-in scenes (how many seeds, alphas, steps, which planners and constraint modes) and
// their values; the expanded sweep must then hold exactly the cross product of the axes,
// each case once, with unique ids, in a fixed order, the same on a second expansion. A sweep
// it refuses must be refused with an InputError (too many cases, a bad value).

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "groundstar/common/error.hpp"
#include "groundstar/experiment/sweep.hpp"
#include "sweep_internal.hpp"

namespace {

// Reads the input a byte at a time; past its end, zeros.
struct Bytes {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  unsigned next() { return at < size ? data[at++] : 0u; }
};

std::string list(const std::vector<std::string>& items) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
  return s + "]";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  // Values may repeat (a duplicate must be refused) and may be out of range (refused too).
  std::vector<std::string> seeds, alphas, steps;
  for (unsigned n = in.next() % 6; n > 0; --n) seeds.push_back(std::to_string(in.next()));
  for (unsigned n = in.next() % 40; n > 0; --n) {
    alphas.push_back(std::to_string(int(in.next()) - 8));  // a few negative: refused
  }
  for (unsigned n = in.next() % 40; n > 0; --n) {
    steps.push_back(std::to_string(0.001 * (1 + in.next() * 4)));
  }
  const unsigned modes = in.next();
  std::vector<std::string> planners, constraints;
  if (modes & 1) planners.push_back("octree");
  if (modes & 2) planners.push_back("grid");
  if (modes & 4) constraints.push_back("hard");
  if (modes & 8) constraints.push_back("soft");
  if (modes & 16) constraints.push_back("soft+hard");
  const unsigned scene_bits = in.next();
  std::vector<std::string> scenes;
  if (scene_bits & 1) scenes.push_back("paper-s1");  // seeded
  if (scene_bits & 2) scenes.push_back("step:0.05");
  if (scene_bits & 4) scenes.push_back("yard");
  if (scenes.empty()) scenes.push_back("step:0.1");

  std::string yaml = "sweep: fuzz\nsim: false\nscenes: " + list(scenes) + "\n";
  yaml += "vehicles: [ugv-small" + std::string(modes & 32 ? ", ugv-large" : "") + "]\n";
  if (!seeds.empty()) yaml += "seeds: " + list(seeds) + "\n";
  std::string planner;
  if (!alphas.empty()) planner += "  alpha: " + list(alphas) + "\n";
  if (!steps.empty()) planner += "  max_step_m: " + list(steps) + "\n";
  if (!planners.empty()) planner += "  planner: " + list(planners) + "\n";
  if (!constraints.empty()) planner += "  constraints: " + list(constraints) + "\n";
  if (!planner.empty()) yaml += "planner:\n" + planner;

  try {
    const YAML::Node root = YAML::Load(yaml);
    const auto spec = groundstar::experiment::load_sweep_yaml(root, "fuzz.yaml");
    std::size_t expected = 0;
    const std::size_t vehicles = modes & 32 ? 2 : 1;
    const std::size_t per_setting = std::max<std::size_t>(1, alphas.size()) *
                                    std::max<std::size_t>(1, steps.size()) *
                                    std::max<std::size_t>(1, planners.size()) *
                                    std::max<std::size_t>(1, constraints.size()) * vehicles;
    for (const std::string& s : scenes) {
      expected += (s == "paper-s1" ? std::max<std::size_t>(1, seeds.size()) : 1) * per_setting;
    }
    if (spec.cases.size() != expected) std::abort();
    std::set<std::string> ids;
    for (std::size_t i = 0; i < spec.cases.size(); ++i) {
      if (spec.cases[i].index != i || !ids.insert(spec.cases[i].id).second) std::abort();
    }
    const auto again = groundstar::experiment::load_sweep_yaml(YAML::Load(yaml), "fuzz.yaml");
    for (std::size_t i = 0; i < spec.cases.size(); ++i) {
      if (again.cases[i].id != spec.cases[i].id) std::abort();
    }
  } catch (const groundstar::InputError&) {
  }
  return 0;
}
