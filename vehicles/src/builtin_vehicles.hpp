#pragma once
#include <string_view>
#include <utility>
#include <vector>

namespace groundstar::vehicles::detail {
/// (name, YAML text) of every file in vehicles/data/.
const std::vector<std::pair<std::string_view, std::string_view>>& builtin_vehicle_yaml();
}  // namespace groundstar::vehicles::detail
