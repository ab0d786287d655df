#include "groundstar/common/yaml_fields.hpp"

#include <yaml-cpp/depthguard.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"

namespace groundstar::yaml {

Context Context::child(std::string_view key) const {
  Context c{file, path};
  c.path = path.empty() ? std::string(key) : path + "." + std::string(key);
  return c;
}

std::string Context::where(std::string_view key) const {
  std::string field = path;
  if (!key.empty()) field = field.empty() ? std::string(key) : field + "." + std::string(key);
  if (field.empty()) return file;
  return file + ": field '" + field + "'";
}

std::string describe(const YAML::Node& node) {
  if (!node || node.IsNull()) return "(empty)";
  // A value may be a whole file parsed as YAML (a vehicle: naming a text file): at most a
  // line of it is shown.
  if (node.IsScalar()) return "'" + files::echo(node.Scalar()) + "'";
  std::string s = YAML::Dump(node);
  std::replace(s.begin(), s.end(), '\n', ' ');
  return "'" + files::echo(s) + "'";
}

YAML::Node load_text(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw InputError(file + ": YAML nested more than " + std::to_string(e.depth() - 1) +
                     " levels deep (lists or mappings inside each other)");
  } catch (const YAML::ParserException& e) {
    throw InputError(file + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                     ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

YAML::Node load_section(const std::string& text, const std::string& file,
                        std::string_view section) {
  if (text.empty()) return YAML::Node();
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ": field '" + std::string(section) + "': " + e.msg);
  }
}

YAML::Node load_file(const std::string& file) {
  return load_text(files::read_input_file(file, files::kMaxYamlFileBytes, file), file);
}

void require_keys(const YAML::Node& node, const Context& ctx,
                  std::initializer_list<std::string_view> allowed) {
  if (!node.IsMap()) {
    throw InputError(ctx.where() + " must be a mapping, got " + describe(node));
  }
  std::vector<std::string> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) {
      throw InputError(ctx.where() + ": key " + describe(kv.first) + " is not a field name");
    }
    const std::string key = kv.first.Scalar();
    // yaml-cpp keeps the first of two equal keys; a hand-written file meant one of them.
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      throw InputError(ctx.where(key) + ": given twice");
    }
    seen.push_back(key);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      throw InputError(ctx.where(key) + ": unknown field (allowed: " + list + ")");
    }
  }
}

YAML::Node require(const YAML::Node& node, const Context& ctx, std::string_view key) {
  YAML::Node v = node[std::string(key)];
  if (!v || v.IsNull()) throw InputError(ctx.where(key) + ": missing required field");
  return v;
}

namespace {
double to_double(const YAML::Node& v, const Context& ctx, std::string_view key) {
  double d = 0.0;
  if (!v.IsScalar() || !YAML::convert<double>::decode(v, d)) {
    throw InputError(ctx.where(key) + " = " + describe(v) + ": expected a number");
  }
  if (!std::isfinite(d)) throw InputError(ctx.where(key) + " = " + describe(v) + ": not finite");
  return d;
}
}  // namespace

double get_double(const YAML::Node& node, const Context& ctx, std::string_view key) {
  return to_double(require(node, ctx, key), ctx, key);
}

double get_double(const YAML::Node& node, const Context& ctx, std::string_view key,
                  double fallback) {
  YAML::Node v = node[std::string(key)];
  if (!v || v.IsNull()) return fallback;
  return to_double(v, ctx, key);
}

int get_int(const YAML::Node& node, const Context& ctx, std::string_view key, int fallback) {
  YAML::Node v = node[std::string(key)];
  if (!v || v.IsNull()) return fallback;
  int i = 0;
  if (!v.IsScalar() || !YAML::convert<int>::decode(v, i)) {
    throw InputError(ctx.where(key) + " = " + describe(v) + ": expected an integer");
  }
  return i;
}

bool get_bool(const YAML::Node& node, const Context& ctx, std::string_view key, bool fallback) {
  YAML::Node v = node[std::string(key)];
  if (!v || v.IsNull()) return fallback;
  bool b = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b)) {
    throw InputError(ctx.where(key) + " = " + describe(v) + ": expected true or false");
  }
  return b;
}

std::string get_string(const YAML::Node& node, const Context& ctx, std::string_view key) {
  YAML::Node v = require(node, ctx, key);
  if (!v.IsScalar()) throw InputError(ctx.where(key) + " = " + describe(v) + ": expected text");
  return v.Scalar();
}

std::string get_string(const YAML::Node& node, const Context& ctx, std::string_view key,
                       const std::string& fallback) {
  YAML::Node v = node[std::string(key)];
  if (!v || v.IsNull()) return fallback;
  if (!v.IsScalar()) throw InputError(ctx.where(key) + " = " + describe(v) + ": expected text");
  return v.Scalar();
}

std::array<double, 3> get_vec3(const YAML::Node& node, const Context& ctx, std::string_view key) {
  YAML::Node v = require(node, ctx, key);
  if (!v.IsSequence() || v.size() != 3) {
    throw InputError(ctx.where(key) + " = " + describe(v) + ": expected [x, y, z]");
  }
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) out[i] = to_double(v[i], ctx, key);
  return out;
}

void require_positive(double value, const Context& ctx, std::string_view key) {
  if (!(value > 0.0)) {
    std::ostringstream os;
    os << ctx.where(key) << " = " << value << ": must be > 0";
    throw InputError(os.str());
  }
}

void require_non_negative(double value, const Context& ctx, std::string_view key) {
  if (!(value >= 0.0)) {
    std::ostringstream os;
    os << ctx.where(key) << " = " << value << ": must be >= 0";
    throw InputError(os.str());
  }
}

}  // namespace groundstar::yaml
