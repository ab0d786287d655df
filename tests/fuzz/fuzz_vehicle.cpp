// libFuzzer target: the vehicle-file parser (vehicles::parse_vehicle_yaml: sections, physical
// ranges, the cross-field checks of the running gear). Bad input must be an InputError; a
// vehicle it accepts must have the values the simulator relies on in range.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "groundstar/common/error.hpp"
#include "groundstar/vehicles/vehicle.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const groundstar::vehicles::VehicleSpec v =
        groundstar::vehicles::parse_vehicle_yaml(text, "fuzz.yaml");
    // What an accepted file promises (the simulator mounts count wheels, divides by them).
    const auto& w = v.wheels;
    if (w.count < 2 || w.count > 16 || w.count % 2 != 0) std::abort();
    if (!(w.radius_m > 0 && w.radius_m <= 5) || !(v.body.mass_kg > 0)) std::abort();
    if (!(v.limits.max_step_m > 0) || !std::isfinite(v.limits.footprint_radius_m)) std::abort();
    if (!std::isfinite(v.suspension_stiffness_n_m()) || !std::isfinite(v.total_mass_kg())) {
      std::abort();
    }
  } catch (const groundstar::InputError&) {
  }
  return 0;
}
