#pragma once
// Strict YAML field readers. Every error names the file, the field path and the value,
// so a user can fix a hand-written file from the message alone.

#include <yaml-cpp/yaml.h>

#include <array>
#include <initializer_list>
#include <string>
#include <string_view>

namespace groundstar::yaml {

/// A mapping node plus where it came from ("scene.yaml", "planner").
struct Context {
  std::string file;
  std::string path;  // dotted field path, empty at the document root

  Context child(std::string_view key) const;
  /// "file: field 'a.b'" for messages.
  std::string where(std::string_view key = {}) const;
};

/// Parses a YAML file (a readable regular file of at most files::kMaxYamlFileBytes);
/// throws InputError on unreadable files, syntax errors and too deep nesting.
[[nodiscard]] YAML::Node load_file(const std::string& file);

/// Parses YAML text read from `file` (named in errors) as load_file does.
[[nodiscard]] YAML::Node load_text(const std::string& text, const std::string& file);

/// Parses a section a scene file kept as YAML text (World::planner_yaml, sim_yaml). Empty
/// text or a null document gives a null node; a syntax error throws InputError naming
/// `file` and the section.
[[nodiscard]] YAML::Node load_section(const std::string& text, const std::string& file,
                                      std::string_view section);

/// Throws InputError unless `node` is a mapping whose keys are all in `allowed`.
void require_keys(const YAML::Node& node, const Context& ctx,
                  std::initializer_list<std::string_view> allowed);

/// Throws InputError naming the field when `node[key]` is missing.
YAML::Node require(const YAML::Node& node, const Context& ctx, std::string_view key);

[[nodiscard]] double get_double(const YAML::Node& node, const Context& ctx, std::string_view key);
[[nodiscard]] double get_double(const YAML::Node& node, const Context& ctx, std::string_view key,
                                double fallback);
[[nodiscard]] int get_int(const YAML::Node& node, const Context& ctx, std::string_view key,
                          int fallback);
[[nodiscard]] bool get_bool(const YAML::Node& node, const Context& ctx, std::string_view key,
                            bool fallback);
[[nodiscard]] std::string get_string(const YAML::Node& node, const Context& ctx,
                                     std::string_view key);
[[nodiscard]] std::string get_string(const YAML::Node& node, const Context& ctx,
                                     std::string_view key, const std::string& fallback);
/// A 3-element sequence of finite numbers.
[[nodiscard]] std::array<double, 3> get_vec3(const YAML::Node& node, const Context& ctx,
                                             std::string_view key);

/// Throws InputError "file: field 'k' = v: must be > 0" style messages.
void require_positive(double value, const Context& ctx, std::string_view key);
void require_non_negative(double value, const Context& ctx, std::string_view key);

/// Renders a scalar or small node for an error message.
[[nodiscard]] std::string describe(const YAML::Node& node);

}  // namespace groundstar::yaml
