// Point cloud files: PCD (v0.7, ASCII / binary / binary_compressed), PLY vertex sets and XYZ.

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <span>
#include <string_view>

#include "groundstar/common/contracts.hpp"
#include "groundstar/common/error.hpp"
#include "groundstar/common/output_files.hpp"
#include "groundstar/common/rng.hpp"
#include "groundstar/worlds/point_cloud.hpp"
#include "groundstar/worlds/voxelizer.hpp"

namespace groundstar::worlds {
namespace {

namespace fs = std::filesystem;

// Whitespace-separated words of one line.
std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t j = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > j) out.push_back(line.substr(j, i - j));
  }
  return out;
}

// Reads lines of a header from `bytes` at `pos`; false at the end of the bytes.
bool next_line(const std::string& bytes, std::size_t& pos, std::string_view& line) {
  if (pos >= bytes.size()) return false;
  const std::size_t end = bytes.find('\n', pos);
  const std::size_t stop = end == std::string::npos ? bytes.size() : end;
  line = std::string_view(bytes).substr(pos, stop - pos);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos = end == std::string::npos ? bytes.size() : end + 1;
  return true;
}

std::optional<double> to_double(std::string_view s) {
  double v = 0.0;
  const char* first = s.data();
  if (!s.empty() && s.front() == '+') ++first;
  const auto [p, ec] = std::from_chars(first, s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) {
    // "nan" and "inf" are read by from_chars; anything else that fails is not a number.
    return std::nullopt;
  }
  return v;
}

std::optional<std::uint64_t> to_count(std::string_view s) {
  std::uint64_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
  return v;
}

// Adds a point, refusing or skipping a non-finite one.
class PointSink {
 public:
  PointSink(PointCloud& cloud, const std::string& name, const PointCloudReadOptions& options)
      : cloud_(cloud), name_(name), options_(options) {}

  void reserve(std::uint64_t n) {
    if (n > kMaxCloudPoints) too_many(n);
    cloud_.points.reserve(std::size_t(n));
  }

  void add(double x, double y, double z, std::uint64_t index) {
    if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z))) {
      if (options_.skip_invalid) {
        ++cloud_.invalid_skipped;
        return;
      }
      char buf[160];
      std::snprintf(buf, sizeof buf, ": point %llu = (%g, %g, %g) is not finite",
                    static_cast<unsigned long long>(index), x, y, z);
      throw InputError(name_ + buf +
                       " (skip_invalid: true leaves such points out, as an organised cloud's "
                       "missing returns)");
    }
    if (cloud_.points.size() >= kMaxCloudPoints) too_many(cloud_.points.size() + 1);
    cloud_.points.emplace_back(float(x), float(y), float(z));
  }

  void finish() const {
    if (cloud_.points.empty()) {
      throw InputError(name_ + ": no points" +
                       (cloud_.invalid_skipped
                            ? " (all " + std::to_string(cloud_.invalid_skipped) + " are not finite)"
                            : std::string()));
    }
  }

 private:
  [[noreturn]] void too_many(std::uint64_t n) const {
    throw InputError(name_ + ": " + std::to_string(n) + " points, over the limit of " +
                     std::to_string(kMaxCloudPoints));
  }
  PointCloud& cloud_;
  const std::string& name_;
  const PointCloudReadOptions& options_;
};

// A scalar field of a binary record: its byte offset and how to read it.
enum class Scalar { kI8, kU8, kI16, kU16, kI32, kU32, kF32, kF64 };

std::size_t scalar_size(Scalar s) {
  switch (s) {
    case Scalar::kI8:
    case Scalar::kU8:
      return 1;
    case Scalar::kI16:
    case Scalar::kU16:
      return 2;
    case Scalar::kI32:
    case Scalar::kU32:
    case Scalar::kF32:
      return 4;
    case Scalar::kF64:
      return 8;
  }
  return 0;
}

template <class T>
T load(const unsigned char* p, bool big_endian) {
  std::array<unsigned char, sizeof(T)> b;
  std::memcpy(b.data(), p, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b.begin(), b.end());
  T v;
  std::memcpy(&v, b.data(), sizeof(T));
  return v;
}

double read_scalar(const unsigned char* p, Scalar s, bool big_endian) {
  switch (s) {
    case Scalar::kI8:
      return double(load<std::int8_t>(p, big_endian));
    case Scalar::kU8:
      return double(load<std::uint8_t>(p, big_endian));
    case Scalar::kI16:
      return double(load<std::int16_t>(p, big_endian));
    case Scalar::kU16:
      return double(load<std::uint16_t>(p, big_endian));
    case Scalar::kI32:
      return double(load<std::int32_t>(p, big_endian));
    case Scalar::kU32:
      return double(load<std::uint32_t>(p, big_endian));
    case Scalar::kF32:
      return double(load<float>(p, big_endian));
    case Scalar::kF64:
      return load<double>(p, big_endian);
  }
  return 0.0;
}

// --- LZF (liblzf's format, as PCD's binary_compressed uses it) ------------------------------

// Decompresses `in` into exactly `out_size` bytes; nothing when the stream is corrupt or
// holds another size.
std::optional<std::string> lzf_decompress(std::string_view in, std::size_t out_size) {
  std::string out(out_size, '\0');
  std::size_t ip = 0, op = 0;
  const auto* src = reinterpret_cast<const unsigned char*>(in.data());
  while (ip < in.size()) {
    std::size_t ctrl = src[ip++];
    if (ctrl < 32) {  // a run of ctrl + 1 literal bytes
      ++ctrl;
      if (op + ctrl > out_size || ip + ctrl > in.size()) return std::nullopt;
      std::memcpy(out.data() + op, src + ip, ctrl);
      op += ctrl;
      ip += ctrl;
    } else {  // a back reference: len + 2 bytes from `off` + 1 back
      std::size_t len = ctrl >> 5;
      std::size_t off = (ctrl & 0x1f) << 8;
      if (len == 7) {
        if (ip >= in.size()) return std::nullopt;
        len += src[ip++];
      }
      if (ip >= in.size()) return std::nullopt;
      off += src[ip++];
      len += 2;
      if (off + 1 > op || op + len > out_size) return std::nullopt;
      for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - off - 1];  // may overlap
    }
  }
  if (op != out_size) return std::nullopt;
  return out;
}

// --- PCD -------------------------------------------------------------------------------------

struct PcdField {
  std::string name;
  std::size_t size = 4;
  char type = 'F';
  std::size_t count = 1;
  std::size_t offset = 0;  // in a binary record
};

Scalar pcd_scalar(const PcdField& f) {
  if (f.type == 'F') return f.size == 8 ? Scalar::kF64 : Scalar::kF32;
  const bool u = f.type == 'U';
  switch (f.size) {
    case 1:
      return u ? Scalar::kU8 : Scalar::kI8;
    case 2:
      return u ? Scalar::kU16 : Scalar::kI16;
    default:
      return u ? Scalar::kU32 : Scalar::kI32;
  }
}

void parse_pcd(const std::string& bytes, const std::string& name, PointSink& sink) {
  const auto bad = [&](const std::string& why) { return InputError(name + ": " + why); };
  std::vector<PcdField> fields;
  std::optional<std::uint64_t> width, height, points;
  std::string data;
  std::size_t pos = 0;
  std::string_view line;
  bool have_size = false, have_type = false;
  while (data.empty()) {
    if (!next_line(bytes, pos, line)) {
      throw bad("the PCD header ends before its DATA line (truncated, or not a PCD file)");
    }
    const auto w = words(line);
    if (w.empty() || w[0].front() == '#') continue;
    const std::string key = files::to_lower(std::string(w[0]));
    const auto values = std::span(w).subspan(1);
    const auto need_per_field = [&](const char* what) {
      if (fields.empty()) throw bad(std::string("header line ") + what + " before FIELDS");
      if (values.size() != fields.size()) {
        throw bad(std::string("header ") + what + " has " + std::to_string(values.size()) +
                  " values for " + std::to_string(fields.size()) + " FIELDS");
      }
    };
    if (key == "version") {
      continue;  // 0.7 and older .5/.6 lay points out the same way
    } else if (key == "fields" || key == "columns") {
      if (values.empty()) throw bad("header FIELDS names no field");
      fields.clear();
      for (const auto& v : values) fields.push_back({std::string(v)});
    } else if (key == "size") {
      need_per_field("SIZE");
      for (std::size_t i = 0; i < values.size(); ++i) {
        const auto n = to_count(values[i]);
        if (!n || (*n != 1 && *n != 2 && *n != 4 && *n != 8)) {
          throw bad("header SIZE of field '" + fields[i].name + "' = '" + files::echo(values[i]) +
                    "': expected 1, 2, 4 or 8");
        }
        fields[i].size = std::size_t(*n);
      }
      have_size = true;
    } else if (key == "type") {
      need_per_field("TYPE");
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (values[i].size() != 1 ||
            std::string_view("IUF").find(values[i][0]) == std::string::npos) {
          throw bad("header TYPE of field '" + fields[i].name + "' = '" + files::echo(values[i]) +
                    "': expected I, U or F");
        }
        fields[i].type = values[i][0];
      }
      have_type = true;
    } else if (key == "count") {
      need_per_field("COUNT");
      for (std::size_t i = 0; i < values.size(); ++i) {
        const auto n = to_count(values[i]);
        if (!n || *n < 1 || *n > 4096) {
          throw bad("header COUNT of field '" + fields[i].name + "' = '" + files::echo(values[i]) +
                    "': expected 1 to 4096");
        }
        fields[i].count = std::size_t(*n);
      }
    } else if (key == "width" || key == "height" || key == "points") {
      const auto n = values.size() == 1 ? to_count(values[0]) : std::nullopt;
      if (!n) throw bad("header " + key + " = '" + files::echo(line) + "': expected a count");
      (key == "width" ? width : key == "height" ? height : points) = *n;
    } else if (key == "viewpoint") {
      continue;  // a sensor pose; the points are already in the cloud's frame
    } else if (key == "data") {
      if (values.size() != 1) throw bad("header DATA = '" + files::echo(line) + "'");
      data = files::to_lower(std::string(values[0]));
      if (data != "ascii" && data != "binary" && data != "binary_compressed") {
        throw bad("header DATA = '" + files::echo(values[0]) +
                  "': expected ascii, binary or binary_compressed");
      }
    } else {
      throw bad("unknown PCD header line '" + files::echo(line) + "'");
    }
  }
  if (fields.empty() || !have_size || !have_type) {
    throw bad("the PCD header lacks FIELDS, SIZE or TYPE");
  }
  if (!width) throw bad("the PCD header lacks WIDTH");
  const std::uint64_t h = height.value_or(1);
  if (!points) points = *width * h;
  if (*width > kMaxCloudPoints || h > kMaxCloudPoints || *width * h != *points) {
    throw bad("header WIDTH x HEIGHT = " + std::to_string(*width) + " x " + std::to_string(h) +
              " is not POINTS = " + std::to_string(*points));
  }
  std::array<std::optional<std::size_t>, 3> xyz;
  std::size_t record = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    PcdField& f = fields[i];
    f.offset = record;
    record += f.size * f.count;
    for (int k = 0; k < 3; ++k) {
      if (f.name != std::string(1, "xyz"[k])) continue;
      if (f.type != 'F' || (f.size != 4 && f.size != 8) || f.count != 1) {
        throw bad("field '" + f.name + "' is TYPE " + std::string(1, f.type) + " SIZE " +
                  std::to_string(f.size) + " COUNT " + std::to_string(f.count) +
                  ": expected F 4 or F 8, COUNT 1");
      }
      xyz[std::size_t(k)] = i;
    }
  }
  if (!xyz[0] || !xyz[1] || !xyz[2]) throw bad("the PCD has no x, y and z fields");
  sink.reserve(*points);
  const std::uint64_t n = *points;
  const std::size_t body = pos;

  if (data == "ascii") {
    // Values in field order, COUNT of each; the column of x, y and z in a line.
    std::array<std::size_t, 3> column{};
    std::size_t columns = 0;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        if (xyz[std::size_t(k)] == i) column[std::size_t(k)] = columns;
      }
      columns += fields[i].count;
    }
    std::uint64_t index = 0;
    while (index < n) {
      if (!next_line(bytes, pos, line)) {
        throw bad("the data holds " + std::to_string(index) + " of the " + std::to_string(n) +
                  " points the header declares");
      }
      const auto w = words(line);
      if (w.empty()) continue;
      if (w.size() != columns) {
        throw bad("point " + std::to_string(index) + " has " + std::to_string(w.size()) +
                  " values; the fields need " + std::to_string(columns));
      }
      double v[3];
      for (int k = 0; k < 3; ++k) {
        const auto d = to_double(w[column[std::size_t(k)]]);
        if (!d) {
          throw bad("point " + std::to_string(index) + ": " + "xyz"[k] + " = '" +
                    files::echo(w[column[std::size_t(k)]]) + "' is not a number");
        }
        v[k] = *d;
      }
      sink.add(v[0], v[1], v[2], index++);
    }
    return;
  }

  std::string unpacked;
  const unsigned char* base = nullptr;
  bool field_major = false;
  if (data == "binary") {
    if (record == 0 || (bytes.size() - body) / record < n) {
      throw bad("the binary data holds " +
                std::to_string((bytes.size() - body) / std::max<std::size_t>(record, 1)) +
                " of the " + std::to_string(n) + " points the header declares (" +
                std::to_string(record) + " bytes each)");
    }
    base = reinterpret_cast<const unsigned char*>(bytes.data() + body);
  } else {
    if (bytes.size() - body < 8) throw bad("binary_compressed data without its sizes");
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + body);
    const std::uint32_t packed = load<std::uint32_t>(p, false);
    const std::uint32_t size = load<std::uint32_t>(p + 4, false);
    if (std::uint64_t(size) != n * record) {
      throw bad("binary_compressed data unpacks to " + std::to_string(size) + " bytes; " +
                std::to_string(n) + " points of " + std::to_string(record) + " bytes are " +
                std::to_string(n * record));
    }
    if (bytes.size() - body - 8 < packed) {
      throw bad("binary_compressed data is " + std::to_string(bytes.size() - body - 8) +
                " bytes, its header says " + std::to_string(packed) + " (truncated)");
    }
    auto out = lzf_decompress(std::string_view(bytes).substr(body + 8, packed), size);
    if (!out) throw bad("binary_compressed data is corrupt (its LZF stream does not unpack)");
    unpacked = std::move(*out);
    base = reinterpret_cast<const unsigned char*>(unpacked.data());
    field_major = true;  // all points' x, then all y, ...: each field's block in order
  }
  for (std::uint64_t i = 0; i < n; ++i) {
    double v[3];
    for (int k = 0; k < 3; ++k) {
      const PcdField& f = fields[*xyz[std::size_t(k)]];
      const std::size_t at = field_major ? std::size_t(n) * f.offset + std::size_t(i) * f.size
                                         : std::size_t(i) * record + f.offset;
      v[k] = read_scalar(base + at, pcd_scalar(f), false);
    }
    sink.add(v[0], v[1], v[2], i);
  }
}

// --- PLY -------------------------------------------------------------------------------------

struct PlyProperty {
  std::string name;
  Scalar type = Scalar::kF32;
  bool list = false;
};
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};
struct PlyHeader {
  enum class Format { kAscii, kLittle, kBig } format = Format::kAscii;
  std::vector<PlyElement> elements;
  std::size_t body = 0;  // offset of the data
};

std::optional<Scalar> ply_scalar(std::string_view t) {
  if (t == "char" || t == "int8") return Scalar::kI8;
  if (t == "uchar" || t == "uint8") return Scalar::kU8;
  if (t == "short" || t == "int16") return Scalar::kI16;
  if (t == "ushort" || t == "uint16") return Scalar::kU16;
  if (t == "int" || t == "int32") return Scalar::kI32;
  if (t == "uint" || t == "uint32") return Scalar::kU32;
  if (t == "float" || t == "float32") return Scalar::kF32;
  if (t == "double" || t == "float64") return Scalar::kF64;
  return std::nullopt;
}

PlyHeader parse_ply_header(const std::string& bytes, const std::string& name) {
  const auto bad = [&](const std::string& why) { return InputError(name + ": " + why); };
  PlyHeader h;
  std::size_t pos = 0;
  std::string_view line;
  if (!next_line(bytes, pos, line) || words(line).empty() || words(line)[0] != "ply") {
    throw bad("not a PLY file (it does not start with 'ply')");
  }
  bool have_format = false;
  while (true) {
    if (!next_line(bytes, pos, line)) throw bad("the PLY header has no end_header (truncated)");
    const auto w = words(line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() != 3) throw bad("PLY header line '" + files::echo(line) + "'");
      if (w[1] == "ascii") {
        h.format = PlyHeader::Format::kAscii;
      } else if (w[1] == "binary_little_endian") {
        h.format = PlyHeader::Format::kLittle;
      } else if (w[1] == "binary_big_endian") {
        h.format = PlyHeader::Format::kBig;
      } else {
        throw bad("PLY format '" + files::echo(w[1]) + "': expected ascii or binary");
      }
      have_format = true;
    } else if (w[0] == "element") {
      const auto n = w.size() == 3 ? to_count(w[2]) : std::nullopt;
      if (!n) throw bad("PLY header line '" + files::echo(line) + "': expected element NAME COUNT");
      h.elements.push_back({std::string(w[1]), *n, {}});
    } else if (w[0] == "property") {
      if (h.elements.empty()) throw bad("PLY property before any element");
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        p.list = true;
        p.name = std::string(w[4]);
      } else if (w.size() == 3) {
        const auto t = ply_scalar(w[1]);
        if (!t) throw bad("PLY property type '" + files::echo(w[1]) + "' is not a PLY type");
        p.type = *t;
        p.name = std::string(w[2]);
      } else {
        throw bad("PLY header line '" + files::echo(line) + "'");
      }
      h.elements.back().properties.push_back(std::move(p));
    } else {
      throw bad("unknown PLY header line '" + files::echo(line) + "'");
    }
  }
  if (!have_format) throw bad("the PLY header has no format line");
  h.body = pos;
  return h;
}

bool ply_has_faces(const PlyHeader& h) {
  return std::any_of(h.elements.begin(), h.elements.end(), [](const PlyElement& e) {
    return (e.name == "face" || e.name == "tristrips") && e.count > 0;
  });
}

void parse_ply(const std::string& bytes, const std::string& name, PointSink& sink) {
  const auto bad = [&](const std::string& why) { return InputError(name + ": " + why); };
  const PlyHeader h = parse_ply_header(bytes, name);
  if (ply_has_faces(h)) {
    throw bad("the PLY has faces: it is a mesh (name it under meshes: without cloud options)");
  }
  // The vertex element must come first: elements before it could only be skipped by reading
  // them, and no point-set writer puts one there.
  if (h.elements.empty() || h.elements[0].name != "vertex") {
    throw bad("the PLY's first element is not 'vertex'");
  }
  const PlyElement& v = h.elements[0];
  std::array<std::optional<std::size_t>, 3> xyz;
  std::size_t record = 0;
  std::vector<std::size_t> offsets;
  for (std::size_t i = 0; i < v.properties.size(); ++i) {
    const PlyProperty& p = v.properties[i];
    if (p.list) throw bad("vertex property '" + p.name + "' is a list");
    offsets.push_back(record);
    record += scalar_size(p.type);
    for (int k = 0; k < 3; ++k) {
      if (p.name == std::string(1, "xyz"[k])) xyz[std::size_t(k)] = i;
    }
  }
  if (!xyz[0] || !xyz[1] || !xyz[2]) throw bad("the PLY's vertices have no x, y and z");
  sink.reserve(v.count);
  std::size_t pos = h.body;
  if (h.format == PlyHeader::Format::kAscii) {
    std::string_view line;
    std::uint64_t index = 0;
    while (index < v.count) {
      if (!next_line(bytes, pos, line)) {
        throw bad("the data holds " + std::to_string(index) + " of the " + std::to_string(v.count) +
                  " vertices the header declares");
      }
      const auto w = words(line);
      if (w.empty()) continue;
      if (w.size() != v.properties.size()) {
        throw bad("vertex " + std::to_string(index) + " has " + std::to_string(w.size()) +
                  " values for " + std::to_string(v.properties.size()) + " properties");
      }
      double c[3];
      for (int k = 0; k < 3; ++k) {
        const auto d = to_double(w[*xyz[std::size_t(k)]]);
        if (!d) {
          throw bad("vertex " + std::to_string(index) + ": " + "xyz"[k] + " = '" +
                    files::echo(w[*xyz[std::size_t(k)]]) + "' is not a number");
        }
        c[k] = *d;
      }
      sink.add(c[0], c[1], c[2], index++);
    }
    return;
  }
  const bool big = h.format == PlyHeader::Format::kBig;
  if ((bytes.size() - pos) / record < v.count) {
    throw bad("the binary data holds " + std::to_string((bytes.size() - pos) / record) +
              " of the " + std::to_string(v.count) + " vertices the header declares");
  }
  const auto* base = reinterpret_cast<const unsigned char*>(bytes.data() + pos);
  for (std::uint64_t i = 0; i < v.count; ++i) {
    const unsigned char* r = base + std::size_t(i) * record;
    double c[3];
    for (int k = 0; k < 3; ++k) {
      const std::size_t p = *xyz[std::size_t(k)];
      c[k] = read_scalar(r + offsets[p], v.properties[p].type, big);
    }
    sink.add(c[0], c[1], c[2], i);
  }
}

// --- XYZ -------------------------------------------------------------------------------------

void parse_xyz(const std::string& bytes, const std::string& name, PointSink& sink) {
  std::size_t pos = 0;
  std::string_view line;
  std::uint64_t index = 0, line_no = 0;
  while (next_line(bytes, pos, line)) {
    ++line_no;
    std::string text(line);
    std::replace(text.begin(), text.end(), ',', ' ');
    const auto w = words(text);
    if (w.empty() || w[0].front() == '#' || w[0].front() == '/') continue;
    if (w.size() < 3) {
      throw InputError(name + ": line " + std::to_string(line_no) + " = '" + files::echo(line) +
                       "': expected x y z");
    }
    double c[3];
    for (int k = 0; k < 3; ++k) {
      const auto d = to_double(w[std::size_t(k)]);
      if (!d) {
        throw InputError(name + ": line " + std::to_string(line_no) + ": " + "xyz"[k] + " = '" +
                         files::echo(w[std::size_t(k)]) + "' is not a number");
      }
      c[k] = *d;
    }
    sink.add(c[0], c[1], c[2], index++);
  }
}

// --- LAS ------------------------------------------------------------------------------------

// ASPRS LAS 1.0-1.4 (uncompressed): a little-endian header, then fixed-size point records
// whose first 12 bytes are X, Y, Z as int32, scaled and offset by the header's doubles.
template <class T>
T le(const std::string& bytes, std::size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  if constexpr (std::endian::native == std::endian::big && sizeof(T) > 1) {
    auto u = std::bit_cast<
        std::conditional_t<sizeof(T) == 8, std::uint64_t,
                           std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint16_t>>>(v);
    u = sizeof(T) == 8   ? decltype(u)(__builtin_bswap64(u))
        : sizeof(T) == 4 ? decltype(u)(__builtin_bswap32(std::uint32_t(u)))
                         : decltype(u)(__builtin_bswap16(std::uint16_t(u)));
    v = std::bit_cast<T>(u);
  }
  return v;
}

void parse_las(const std::string& bytes, const std::string& name, PointSink& sink) {
  const auto bad = [&](const std::string& why) { return InputError(name + ": " + why); };
  if (bytes.size() < 227 || bytes.compare(0, 4, "LASF") != 0) {
    throw bad("not a LAS file (no 'LASF' signature and 227-byte header)");
  }
  const unsigned major = std::uint8_t(bytes[24]), minor = std::uint8_t(bytes[25]);
  const std::uint16_t header_size = le<std::uint16_t>(bytes, 94);
  const std::uint32_t data_at = le<std::uint32_t>(bytes, 96);
  const std::uint8_t format = std::uint8_t(bytes[104]);
  const std::uint16_t record = le<std::uint16_t>(bytes, 105);
  std::uint64_t count = le<std::uint32_t>(bytes, 107);
  if (major != 1 || minor > 4) {
    throw bad("LAS version " + std::to_string(major) + "." + std::to_string(minor) +
              " (known: 1.0 to 1.4)");
  }
  if (format & 0xC0) {
    throw bad(
        "the points are compressed (LAZ); decompress them first (laszip -i in.laz -o out.las)");
  }
  if (format > 10) throw bad("point data format " + std::to_string(format) + " (known: 0 to 10)");
  if (header_size < 227 || data_at < header_size || data_at > bytes.size()) {
    throw bad("header size " + std::to_string(header_size) + " and point data offset " +
              std::to_string(data_at) + " do not fit a file of " + std::to_string(bytes.size()) +
              " bytes");
  }
  if (record < 12) throw bad("point record length " + std::to_string(record) + " < 12");
  if (minor >= 4 && header_size >= 255 && count == 0) count = le<std::uint64_t>(bytes, 247);
  double scale[3], offset[3];
  for (int k = 0; k < 3; ++k) {
    scale[k] = le<double>(bytes, 131 + 8 * std::size_t(k));
    offset[k] = le<double>(bytes, 155 + 8 * std::size_t(k));
    if (!(std::isfinite(scale[k]) && scale[k] != 0.0 && std::isfinite(offset[k]))) {
      throw bad(std::string("the ") + "xyz"[k] + " scale or offset is zero or not finite");
    }
  }
  const std::uint64_t room = (bytes.size() - data_at) / record;
  if (count > room) {
    throw bad("the point data holds " + std::to_string(room) + " of the " + std::to_string(count) +
              " points the header declares");
  }
  sink.reserve(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::size_t at = data_at + std::size_t(i) * record;
    sink.add(le<std::int32_t>(bytes, at) * scale[0] + offset[0],
             le<std::int32_t>(bytes, at + 4) * scale[1] + offset[1],
             le<std::int32_t>(bytes, at + 8) * scale[2] + offset[2], i);
  }
}

}  // namespace

bool is_point_cloud_file(const fs::path& file) {
  const std::string ext = files::extension_of(file);
  if (ext == ".pcd" || ext == ".xyz" || ext == ".las") return true;
  if (ext != ".ply" || !files::why_unreadable(file).empty()) return false;
  std::ifstream in(file, std::ios::binary);
  std::string head(64 * 1024, '\0');
  in.read(head.data(), std::streamsize(head.size()));
  head.resize(std::size_t(in.gcount()));
  const std::size_t end = head.find("end_header");
  if (end == std::string::npos) return false;
  try {
    return !ply_has_faces(parse_ply_header(head.substr(0, end + 11), file.string()));
  } catch (const InputError&) {
    return false;  // the mesh reader says what is wrong with it
  }
}

PointCloud parse_point_cloud(const std::string& bytes, const std::string& extension,
                             const std::string& name, const PointCloudReadOptions& options) {
  PointCloud cloud;
  PointSink sink(cloud, name, options);
  const std::string ext = files::to_lower(extension);
  if (ext == ".pcd") {
    parse_pcd(bytes, name, sink);
  } else if (ext == ".ply") {
    parse_ply(bytes, name, sink);
  } else if (ext == ".xyz") {
    parse_xyz(bytes, name, sink);
  } else if (ext == ".las") {
    parse_las(bytes, name, sink);
  } else {
    throw InputError(name + ": '" + files::echo(extension) +
                     "' is not a point cloud format (.pcd, .ply, .xyz, .las)");
  }
  sink.finish();
  return cloud;
}

PointCloud read_point_cloud(const fs::path& file, const files::Reach& reach,
                            const std::string& name, const PointCloudReadOptions& options) {
  if (!reach.contains(file)) {
    throw InputError(name + ": outside the folders the world may read (" + reach.describe() +
                     "); --allow-dir adds one");
  }
  const std::string bytes = files::read_input_file(file, kMaxCloudFileBytes, name);
  return parse_point_cloud(bytes, file.extension().string(), name, options);
}

std::vector<Eigen::Vector3f> voxel_filter(const std::vector<Eigen::Vector3f>& points,
                                          double voxel_m, const std::string& name) {
  GS_CHECK(voxel_m > 0.0, "voxel_filter: voxel_m = " + std::to_string(voxel_m));
  if (points.empty()) return {};
  // A cube's key: its three indices from the lowest cube, 21 bits each.
  Eigen::Vector3d lo = points[0].cast<double>();
  for (const Eigen::Vector3f& p : points) lo = lo.cwiseMin(p.cast<double>());
  std::array<double, 3> first{};
  for (int a = 0; a < 3; ++a) first[std::size_t(a)] = std::floor(lo[a] / voxel_m);
  const auto key = [&](const Eigen::Vector3f& p) {
    std::uint64_t k = 0;
    for (int a = 0; a < 3; ++a) {
      const double i = std::floor(double(p[a]) / voxel_m) - first[std::size_t(a)];
      if (!(i < double(1 << 21))) {
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      ": voxel_filter_m = %g: the cloud spans more than 2^21 cubes along %c; use "
                      "a coarser filter",
                      voxel_m, "xyz"[a]);
        throw InputError(name + buf);
      }
      k = (k << 21) | std::uint64_t(i);
    }
    return k;
  };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) order[i] = {key(points[i]), std::uint32_t(i)};
  std::sort(order.begin(), order.end());
  std::vector<Eigen::Vector3f> out;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (; j < order.size() && order[j].first == order[i].first; ++j) {
      sum += points[order[j].second].cast<double>();
    }
    out.push_back((sum / double(j - i)).cast<float>());
    i = j;
  }
  return out;
}

void place_points(std::vector<Eigen::Vector3f>& points, const MeshTransform& transform,
                  const std::string& name) {
  const Eigen::Matrix3d m = mesh_transform_matrix(transform);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3 p = m * points[i].cast<double>() + transform.translation_m;
    if (!(p.array().abs() <= 1e7).all()) {
      char buf[160];
      std::snprintf(buf, sizeof buf, ": point %zu placed at (%g, %g, %g), beyond 1e7 m", i, p.x(),
                    p.y(), p.z());
      throw InputError(name + buf);
    }
    points[i] = p.cast<float>();
  }
}

namespace {

// Uniform in [0, 1) from 53 bits, and a standard normal (Box-Muller): the same numbers on
// every platform, unlike std:: distributions.
double unit(SplitMix64& rng) { return double(rng.next() >> 11) * 0x1.0p-53; }
double normal(SplitMix64& rng) {
  const double u = std::max(unit(rng), 1e-300), v = unit(rng);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
}
// A count with mean `mean`: its floor, plus one with the fractional part's probability.
std::uint64_t count_of(double mean, SplitMix64& rng) {
  const double f = std::floor(mean);
  return std::uint64_t(f) + (unit(rng) < mean - f ? 1 : 0);
}

}  // namespace

std::vector<Eigen::Vector3f> sample_surface(const World& world,
                                            const SurfaceSampleOptions& options) {
  if (!(options.points_per_m2 > 0.0 && std::isfinite(options.points_per_m2)) ||
      !(options.noise_m >= 0.0 && std::isfinite(options.noise_m))) {
    throw InputError(world.source + ": sampling needs points_per_m2 > 0 and noise_m >= 0");
  }
  const auto& mesh = world.mesh;
  double area = 0.0;
  for (const auto& t : mesh.triangles) {
    area += 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                      .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                      .norm();
  }
  const Aabb map = world.grid.bounds();
  const double floor_area = world.floor && options.floor ? map.size().x() * map.size().y() : 0.0;
  const double expected = (area + floor_area) * options.points_per_m2;
  if (expected > double(kMaxCloudPoints)) {
    throw InputError(world.source + ": sampling " + std::to_string(std::uint64_t(expected)) +
                     " points, over the limit of " + std::to_string(kMaxCloudPoints) +
                     "; lower the density");
  }
  SplitMix64 rng(options.seed);
  std::vector<Eigen::Vector3f> points;
  points.reserve(std::size_t(expected * 1.01) + 16);
  const auto add = [&](const Vec3& p) {
    Vec3 q = p;
    if (options.noise_m > 0.0) {
      for (int k = 0; k < 3; ++k) q[k] += options.noise_m * normal(rng);
    }
    points.push_back(q.cast<float>());
  };
  // Where two solids touch (a ramp against a landing), their faces lie on one another facing
  // opposite ways: a scanner sees neither. A point of a face is left out where an opposite
  // face of the same plane covers it. Faces are bucketed by their plane.
  using PlaneKey = std::array<std::int64_t, 4>;
  const auto plane_key = [](const Vec3& n, double d) {
    return PlaneKey{std::llround(n.x() * 1e4), std::llround(n.y() * 1e4), std::llround(n.z() * 1e4),
                    std::llround(d * 1e4)};
  };
  std::map<PlaneKey, std::vector<std::size_t>> planes;
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    const Vec3 cross = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                           .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    if (cross.norm() == 0.0) continue;
    const Vec3 n = cross.normalized();
    planes[plane_key(n, n.dot(mesh.vertices[t[0]]))].push_back(i);
  }
  const auto covered = [&](const Vec3& q, const std::vector<std::size_t>* opposite) {
    if (!opposite) return false;
    for (const std::size_t i : *opposite) {
      const auto& t = mesh.triangles[i];
      const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
      const Vec3 n = (b - a).cross(c - a);
      // Inside when q is on the inner side of each edge (within a micrometre).
      const double eps = 1e-6 * n.norm();
      if (n.dot((b - a).cross(q - a)) >= -eps && n.dot((c - b).cross(q - b)) >= -eps &&
          n.dot((a - c).cross(q - c)) >= -eps) {
        return true;
      }
    }
    return false;
  };
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Vec3 cross = (b - a).cross(c - a);
    const double tri_area = 0.5 * cross.norm();
    const Vec3 normal = tri_area > 0.0 ? Vec3(cross.normalized()) : Vec3::Zero();
    // A face turned down onto the floor (an obstacle's underside) is hidden by the floor.
    if (world.floor && normal.z() < -0.5 && std::max({a.z(), b.z(), c.z()}) <= map.min.z() + 1e-6) {
      continue;
    }
    const auto found =
        tri_area > 0.0 ? planes.find(plane_key(-normal, -normal.dot(a))) : planes.end();
    const std::vector<std::size_t>* opposite = found == planes.end() ? nullptr : &found->second;
    // A tenth of a millimetre inside the surface (against its outward normal): a face on a
    // cell boundary then marks the cells of its own solid, as the mesh does, not the cells
    // across the boundary.
    const Vec3 inward = tri_area > 0.0 ? Vec3(-1e-4 * cross.normalized()) : Vec3::Zero();
    for (std::uint64_t n = count_of(tri_area * options.points_per_m2, rng); n > 0; --n) {
      double u = unit(rng), v = unit(rng);
      if (u + v > 1.0) {
        u = 1.0 - u;
        v = 1.0 - v;
      }
      const Vec3 q = a + u * (b - a) + v * (c - a);
      if (!covered(q, opposite)) add(q + inward);
    }
  }
  if (floor_area > 0.0) {
    // The floor under an obstacle standing on it is hidden too: no points where the cell on
    // the floor is solid.
    const ColumnOccupancy cells = mesh.empty() ? ColumnOccupancy() : voxelize_columns(world);
    for (std::uint64_t n = count_of(floor_area * options.points_per_m2, rng); n > 0; --n) {
      const Vec3 q(map.min.x() + unit(rng) * map.size().x(),
                   map.min.y() + unit(rng) * map.size().y(), map.min.z() - 1e-4);
      const int cx = std::clamp(int((q.x() - map.min.x()) / world.grid.resolution_m), 0,
                                world.grid.size_cells[0] - 1);
      const int cy = std::clamp(int((q.y() - map.min.y()) / world.grid.resolution_m), 0,
                                world.grid.size_cells[1] - 1);
      if (!mesh.empty() && cells.occupied({cx, cy, 0})) continue;
      add(q);
    }
  }
  return points;
}

void write_pcd(const fs::path& file, const std::vector<Eigen::Vector3f>& points) {
  AtomicOutputFile atomic(file);  // appears whole or not at all
  std::ostream& out = atomic.stream();
  out << "# .PCD v0.7 - Point Cloud Data file format (written by groundstar)\n"
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << points.size()
      << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points.size() << "\nDATA binary\n";
  for (const Eigen::Vector3f& p : points) {
    float xyz[3] = {p.x(), p.y(), p.z()};
    if constexpr (std::endian::native == std::endian::big) {
      for (float& f : xyz)
        f = std::bit_cast<float>(__builtin_bswap32(std::bit_cast<std::uint32_t>(f)));
    }
    out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
  }
  atomic.commit();
}

}  // namespace groundstar::worlds
