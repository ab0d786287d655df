#include "groundstar/worlds/mesh_io.hpp"

#include <assimp/BaseImporter.h>
#include <assimp/DefaultIOSystem.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>  // cross()
#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <bit>
#include <cctype>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "groundstar/common/error.hpp"
#include "groundstar/common/files.hpp"

namespace groundstar::worlds {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxCoordinate = 1e7;  // metres; beyond this doubles lose sub-mm precision

// Assimp messages sometimes span lines; ours must stay one line.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// Fails early with a message users understand; assimp only says "Unable to open file", and
// opening a FIFO would block.
void check_readable(const fs::path& file, const std::string& name) {
  if (files::check_input_file(file, files::kMaxMeshFileBytes, name) == 0) {
    throw InputError(name + ": file is empty");
  }
}

// Every file assimp opens passes here: the mesh and what it names (an OBJ's mtllib, a
// glTF's buffers and images). assimp's own system opens any path it composes, `../..` and
// FIFOs included (a FIFO blocks the run for ever). The first refusal is kept for the error.
class ConfinedIOSystem final : public Assimp::DefaultIOSystem {
 public:
  explicit ConfinedIOSystem(files::Reach reach) : reach_(std::move(reach)) {}

  bool Exists(const char* file) const override { return admit(file); }

  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (std::string_view(mode).find_first_of("wa+") != std::string_view::npos) {
      note(file, "opened for writing");
      return nullptr;
    }
    return admit(file) ? Assimp::DefaultIOSystem::Open(file, mode) : nullptr;
  }

  const std::string& refusal() const { return refusal_; }

 private:
  bool admit(const char* file) const {
    const fs::path path(file);
    if (!reach_.contains(path)) {
      note(file, "outside the folders the world may read (" + reach_.describe() +
                     "); --allow-dir DIR allows another");
      return false;
    }
    const std::string why = files::why_unreadable(path);
    // A missing sidecar is assimp's to handle: an OBJ's missing materials are no error.
    if (why == "no such file") return false;
    if (!why.empty()) {
      note(file, why);
      return false;
    }
    std::error_code ec;
    if (fs::file_size(path, ec) > files::kMaxMeshFileBytes) {
      note(file, "over the limit of " + std::to_string(files::kMaxMeshFileBytes) + " bytes");
      return false;
    }
    return true;
  }

  void note(const char* file, const std::string& why) const {
    if (refusal_.empty()) refusal_ = "refused to open '" + files::echo(file) + "': " + why;
  }

  files::Reach reach_;
  mutable std::string refusal_;  // Exists() is const in assimp's interface
};

Eigen::Matrix3d axis_rotation(int axis, double deg) {
  const double r = deg * std::numbers::pi / 180.0;
  const double c = std::cos(r);
  const double s = std::sin(r);
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  const int a = (axis + 1) % 3;
  const int b = (axis + 2) % 3;
  m(a, a) = c;
  m(a, b) = -s;
  m(b, a) = s;
  m(b, b) = c;
  return m;
}

// Keys on exact bit patterns; -0.0 is folded into 0.0 so mirrored exports still join.
struct PositionKey {
  std::array<std::uint64_t, 3> bits;
  bool operator==(const PositionKey&) const = default;
};
struct PositionKeyHash {
  std::size_t operator()(const PositionKey& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::uint64_t b : k.bits) h = (h ^ b) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};
PositionKey key_of(const Vec3& p) {
  PositionKey k{};
  for (int i = 0; i < 3; ++i) k.bits[i] = std::bit_cast<std::uint64_t>(p[i] + 0.0);
  return k;
}

bool degenerate(const std::vector<Vec3>& v, const std::array<std::uint32_t, 3>& t) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Vec3& a = v[t[0]];
  const Vec3 e1 = v[t[1]] - a;
  const Vec3 e2 = v[t[2]] - a;
  const double longest = std::max({e1.squaredNorm(), e2.squaredNorm(), (e2 - e1).squaredNorm()});
  // Twice the area relative to the longest edge squared: scale-free sliver test.
  return e1.cross(e2).norm() <= 1e-12 * longest;
}

// A triangle's corners rotated so the smallest index leads: the same key for the same
// triangle with the same winding, a different key for the opposite winding.
struct TriangleKeyHash {
  std::size_t operator()(const std::array<std::uint32_t, 3>& t) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::uint32_t i : t) h = (h ^ i) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};
std::array<std::uint32_t, 3> rotated_key(const std::array<std::uint32_t, 3>& t) {
  const int lead = t[0] <= t[1] && t[0] <= t[2] ? 0 : (t[1] <= t[2] ? 1 : 2);
  return {t[std::size_t(lead)], t[std::size_t((lead + 1) % 3)], t[std::size_t((lead + 2) % 3)]};
}

// Joins equal positions, drops degenerate triangles, repeated copies of a triangle and
// unreferenced vertices. Copies (same corners, same winding) are a doubled face, not more
// surface: a file of 10^6 copies of one quad made the voxeliser's solid fill store 10^6
// crossings per column (out of memory after minutes), and an even number of copies cancelled
// out in the parity fill, so the surface vanished. The same corners with the opposite winding
// are two solids touching and are both kept.
TriangleMesh weld_and_clean(const TriangleMesh& in, MeshLoadStats& stats) {
  std::unordered_map<PositionKey, std::uint32_t, PositionKeyHash> first;
  first.reserve(in.vertices.size());
  std::vector<std::uint32_t> canonical(in.vertices.size());
  for (std::size_t i = 0; i < in.vertices.size(); ++i) {
    auto [it, inserted] = first.emplace(key_of(in.vertices[i]), static_cast<std::uint32_t>(i));
    canonical[i] = it->second;
    if (!inserted) ++stats.vertices_welded;
  }
  std::vector<std::uint32_t> remap(in.vertices.size(), UINT32_MAX);
  std::unordered_set<std::array<std::uint32_t, 3>, TriangleKeyHash> seen;
  seen.reserve(in.triangles.size());
  TriangleMesh out;
  for (const auto& t : in.triangles) {
    const std::array<std::uint32_t, 3> c{canonical[t[0]], canonical[t[1]], canonical[t[2]]};
    if (degenerate(in.vertices, c)) {
      ++stats.degenerate_dropped;
      continue;
    }
    if (!seen.insert(rotated_key(c)).second) {
      ++stats.duplicates_dropped;
      continue;
    }
    std::array<std::uint32_t, 3> o{};
    for (int k = 0; k < 3; ++k) {
      std::uint32_t& r = remap[c[k]];
      if (r == UINT32_MAX) {
        r = static_cast<std::uint32_t>(out.vertices.size());
        out.vertices.push_back(in.vertices[c[k]]);
      }
      o[k] = r;
    }
    out.triangles.push_back(o);
  }
  return out;
}

bool has_faces(const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh* am = scene.mMeshes[m];
    if (am == nullptr) continue;
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      if (am->mFaces[f].mNumIndices >= 3) return true;
    }
  }
  return false;
}

}  // namespace

Eigen::Matrix3d mesh_transform_matrix(const MeshTransform& transform) {
  Eigen::Matrix3d up = Eigen::Matrix3d::Identity();
  if (transform.up_axis == UpAxis::kY) {
    // (x, y, z) -> (x, -z, y): a +90 degree turn about x.
    up << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  }
  const Eigen::Matrix3d rot = axis_rotation(2, transform.rotation_deg.z()) *
                              axis_rotation(1, transform.rotation_deg.y()) *
                              axis_rotation(0, transform.rotation_deg.x());
  return rot * transform.scale.asDiagonal() * up;
}

void validate_mesh(const TriangleMesh& mesh, const std::string& source) {
  if (mesh.triangles.empty()) {
    throw InputError(source + ": no triangles (only points/lines or empty)");
  }
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& v = mesh.vertices[i];
    if (!v.allFinite()) {
      throw InputError(source + ": vertex " + std::to_string(i) + " is not finite " +
                       format_point(v));
    }
    if (v.cwiseAbs().maxCoeff() > kMaxCoordinate) {
      throw InputError(source + ": vertex " + std::to_string(i) + " " + format_point(v) +
                       " is beyond 1e7 m from the origin; check the units or scale");
    }
  }
  const auto n = mesh.vertices.size();
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (std::uint32_t idx : mesh.triangles[i]) {
      if (idx >= n) {
        throw InputError(source + ": triangle " + std::to_string(i) + " uses vertex index " +
                         std::to_string(idx) + " but there are only " + std::to_string(n) +
                         " vertices");
      }
    }
  }
}

TriangleMesh load_mesh_file(const std::filesystem::path& file, const MeshTransform& transform) {
  MeshLoadStats stats;
  return load_mesh_file(file, transform, stats);
}

namespace {

// assimp 5.2 picks the reader of a file's extension, but when every reader of that extension
// declines the content (both glTF readers, for a .gltf that is not glTF) or no reader has the
// extension, it offers the file to all ~40 readers in turn, and any of them may take it: a
// .gltf holding PLY text reached the PLY reader and hung (found by fuzz_mesh, twice). A file
// is read only by the readers of its own extension, so the checks below cover what is read.
void check_format_gate(const std::filesystem::path& file, const std::string& name,
                       const Assimp::Importer& importer) {
  std::string lower = file.filename().string();
  for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
  std::vector<const Assimp::BaseImporter*> readers;
  for (std::size_t i = 0; i < importer.GetImporterCount(); ++i) {
    Assimp::BaseImporter* reader = importer.GetImporter(i);
    std::set<std::string> extensions;
    reader->GetExtensionList(extensions);
    // Whole suffixes, as assimp compares them: "mesh.xml" is an extension too.
    for (const std::string& e : extensions) {
      if (lower.size() > e.size() && lower.ends_with(e) &&
          lower[lower.size() - e.size() - 1] == '.') {
        readers.push_back(reader);
        break;
      }
    }
  }
  if (readers.empty()) {
    std::string known;
    importer.GetExtensionList(known);  // "*.3ds;*.obj;..."
    std::replace(known.begin(), known.end(), ';', ' ');
    throw InputError(name + ": unknown mesh format '" + file.extension().string() +
                     "' (assimp reads " + known + ")");
  }
  if (readers.size() == 1) return;  // assimp takes it without asking, as the format's own
  for (const Assimp::BaseImporter* reader : readers) {
    if (reader->CanRead(file.string(), importer.GetIOHandler(), true)) return;
  }
  std::string format = readers.front()->GetInfo()->mName;  // "glTF Importer"
  if (format.ends_with(" Importer")) format.resize(format.size() - 9);
  throw InputError(name + ": assimp cannot read it: its content is not " + format +
                   " (no reader of '" + file.extension().string() + "' files accepts it)");
}

// What assimp 5.2's OFF and PLY readers do not survive, refused before they see the file.
// Their headers declare element counts that assimp allocates for before reading them; a
// 60-byte file declaring 10^9 vertices would take gigabytes. Every element needs at least
// one byte of the file, so a count beyond the file size is refused up front. PLY headers
// must follow the grammar and end; ASCII OFF face indices must be in range.
void check_off_and_ply(const std::filesystem::path& file, const std::string& name) {
  const std::string ext = files::extension_of(file);
  if (ext != ".off" && ext != ".ply") return;  // check_format_gate keeps other files from them
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) return;
  std::ifstream in(file, std::ios::binary);
  std::string line;
  double declared = 0.0;
  const auto refuse = [&] {
    std::ostringstream os;
    os << name << ": header declares " << declared << " elements but the file has only " << size
       << " bytes (truncated or corrupt)";
    throw InputError(os.str());
  };
  if (ext == ".off") {
    // The header keyword with its optional prefixes (ST texture, C colour, N normal, 4
    // homogeneous, n dimension: assimp reads them all), or none: the counts come first.
    std::getline(in, line);
    std::istringstream first(line);
    std::string tag;
    first >> tag;
    const bool keyword = tag.size() >= 3 && tag.ends_with("OFF") &&
                         tag.find_first_not_of("STCN4n") == tag.size() - 3;
    // [dimension,] vertices, faces: on the keyword's line or the next non-comment lines.
    const std::size_t wanted = keyword && tag.find('n') != std::string::npos ? 3 : 2;
    std::vector<double> counts;
    const auto take = [&](std::istringstream& words) {
      for (double x; counts.size() < wanted && words >> x;) counts.push_back(x);
    };
    if (keyword) {
      take(first);
    } else {
      std::istringstream whole(line);
      take(whole);
    }
    while (counts.size() < wanted && std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream words(line);
      const std::size_t before = counts.size();
      take(words);
      if (counts.size() == before) break;  // not a counts line: assimp names the problem
    }
    if (counts.size() < wanted) return;
    const double nv = counts[wanted - 2], nf = counts[wanted - 1];
    declared = nv + nf;
    if (declared > double(size)) refuse();
    // assimp's OFF reader clamps out-of-range face indices (wrong geometry, no error), so
    // ASCII OFF faces are checked here, whatever the header's variant.
    const auto next_line = [&](std::string& out) {
      while (std::getline(in, out)) {
        const auto first_char = out.find_first_not_of(" \t\r");
        if (first_char != std::string::npos && out[first_char] != '#') return true;
      }
      return false;
    };
    for (double v = 0; v < nv; ++v) {
      if (!next_line(line)) return;  // truncated: assimp reports it
    }
    for (long f = 0; f < long(nf) && next_line(line); ++f) {
      std::istringstream face(line);
      long k = 0;
      face >> k;
      for (long i = 0; i < k; ++i) {
        long idx = 0;
        if (!(face >> idx)) break;
        if (idx < 0 || double(idx) >= nv) {
          throw InputError(name + ": face " + std::to_string(f) + " uses vertex " +
                           std::to_string(idx) + " of " + std::to_string(long(nv)));
        }
      }
    }
    return;
  } else {
    bool ended = false;
    std::getline(in, line);
    // assimp takes the magic number in any case ("plY" too: found by fuzz_mesh, whose header
    // then lacked end_header and hung), so this does.
    std::string magic = line.substr(0, 3);
    for (char& c : magic) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (magic != "ply") return;  // assimp names what is wrong with the magic number
    // assimp 5.2's PLY reader writes out of bounds on malformed headers (found by fuzz_mesh:
    // heap corruption, then a crash in a later free), so the header must follow the grammar
    // exactly before assimp sees it.
    int line_no = 1;
    const auto bad = [&](const std::string& why) {
      // The line as printable text, at most 60 characters: a corrupt file is binary.
      std::string shown;
      for (const char c : line.substr(0, 60)) {
        shown += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
      }
      if (line.size() > 60) shown += "...";
      return InputError(name + ": PLY header line " + std::to_string(line_no) + " '" + shown +
                        "': " + why);
    };
    const auto scalar_type = [](const std::string& t) {
      static constexpr std::array<std::string_view, 16> kTypes = {
          "char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
          "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
      return std::find(kTypes.begin(), kTypes.end(), t) != kTypes.end();
    };
    const auto integer_type = [&](const std::string& t) {
      return scalar_type(t) && t.find("float") == std::string::npos && t != "double";
    };
    bool in_element = false;
    while (std::getline(in, line)) {
      ++line_no;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      std::istringstream words(line);
      std::vector<std::string> w;
      for (std::string t; words >> t;) w.push_back(t);
      if (line_no == 2) {
        if (w.size() != 3 || w[0] != "format" ||
            (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian")) {
          throw bad("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
        }
        continue;
      }
      if (w.empty()) throw bad("empty header line");
      if (w[0] == "comment" || w[0] == "obj_info") continue;
      // The keyword alone on its line: "end_headerX" is no end either, and hangs assimp too.
      if (w[0] == "end_header" && w.size() == 1) {
        ended = true;
        break;
      }
      if (w[0] == "element") {
        if (w.size() != 3 || w[2].find_first_not_of("0123456789") != std::string::npos ||
            w[2].size() > 12) {
          throw bad("expected 'element NAME COUNT' with a whole COUNT");
        }
        declared += std::stod(w[2]);
        in_element = true;
        continue;
      }
      if (w[0] == "property") {
        if (!in_element) throw bad("a property before any element");
        const bool scalar = w.size() == 3 && scalar_type(w[1]);
        const bool list =
            w.size() == 5 && w[1] == "list" && integer_type(w[2]) && scalar_type(w[3]);
        if (!scalar && !list) {
          throw bad("expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
        }
        continue;
      }
      const bool looks_like_data = w[0].find_first_not_of("0123456789+-.eE") == std::string::npos;
      throw bad(
          std::string("not comment, obj_info, element, property or end_header") +
          (looks_like_data ? " (data before end_header: is the end_header line missing?)" : ""));
    }
    // assimp 5.2's PLY reader never returns on a header without end_header (found by
    // fuzz_mesh: it seeks and re-reads at the end of the file for ever), so that is refused.
    if (!ended) {
      throw InputError(name + ": PLY header has no end_header line (truncated or corrupt)");
    }
  }
  if (declared > double(size)) refuse();
}

}  // namespace

TriangleMesh read_mesh_triangles(const fs::path& file, const files::Reach& reach,
                                 const std::string& name) {
  if (!reach.contains(file)) {
    throw InputError(name + ": outside the folders the world may read (" + reach.describe() +
                     "); --allow-dir DIR allows another");
  }
  check_readable(file, name);
  Assimp::Importer importer;
  auto* io = new ConfinedIOSystem(reach);
  importer.SetIOHandler(io);  // the importer owns it
  const auto check_io = [&] {
    if (!io->refusal().empty()) throw InputError(name + ": " + io->refusal());
  };
  check_format_gate(file, name, importer);
  check_off_and_ply(file, name);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Two phases. Reading with ValidateDataStructure rejects out-of-range indices (a PLY face
  // `3 0 1 -1` crashes Triangulate otherwise); then the primitive types of every mesh are
  // recounted from its faces, since a truncated file can claim polygons it lacks and trip
  // an assertion (an abort) in Triangulate; and every vertex is checked finite, since the
  // join of identical vertices drops a triangle with a NaN corner; only then does
  // post-processing run.
  const unsigned post = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                        aiProcess_PreTransformVertices | aiProcess_SortByPType;
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(name, aiProcess_ValidateDataStructure);
    check_io();
    if (scene != nullptr) {
      // The importer owns the scene and post-processes it in place; fixing the counts the
      // steps rely on first is the supported way to hand it a consistent one.
      aiScene* mutable_scene = const_cast<aiScene*>(scene);
      for (unsigned m = 0; m < mutable_scene->mNumMeshes; ++m) {
        aiMesh* am = mutable_scene->mMeshes[m];
        if (am == nullptr) continue;
        unsigned types = 0;
        for (unsigned f = 0; f < am->mNumFaces; ++f) {
          const unsigned n = am->mFaces[f].mNumIndices;
          if (n == 0) {
            throw InputError(name + ": face " + std::to_string(f) +
                             " has no vertices (a truncated or broken file)");
          }
          types |= n == 1   ? aiPrimitiveType_POINT
                   : n == 2 ? aiPrimitiveType_LINE
                   : n == 3 ? aiPrimitiveType_TRIANGLE
                            : aiPrimitiveType_POLYGON;
        }
        am->mPrimitiveTypes = types;
        for (unsigned v = 0; v < am->mNumVertices; ++v) {
          const aiVector3D& p = am->mVertices[v];
          const Vec3 q(p.x, p.y, p.z);
          if (!q.allFinite()) {
            throw InputError(
                name + ": vertex " + std::to_string(v) +
                (mutable_scene->mNumMeshes > 1 ? " of mesh " + std::to_string(m) : std::string()) +
                " is not finite " + format_point(q));
          }
        }
      }
      scene = importer.ApplyPostProcessing(post);
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // assimp normally reports by return value
    check_io();
    throw InputError(name + ": assimp cannot read it: " + one_line(e.what()));
  }
  if (scene == nullptr) {
    const std::string why = one_line(importer.GetErrorString());
    // Post-processing fails ("No meshes remaining", "all meshes are orphaned") when a file
    // parses but holds no faces; a raw re-read tells that apart from an unreadable file.
    // The re-read validates too: without it assimp's scene preprocessing dereferences the
    // out-of-range indices of a broken OFF file (a SEGV found by fuzz_mesh).
    Assimp::Importer raw_importer;
    raw_importer.SetIOHandler(new ConfinedIOSystem(reach));
    const aiScene* raw = raw_importer.ReadFile(name, aiProcess_ValidateDataStructure);
    // Validation itself refuses a scene without meshes or faces; that is "no triangles" too.
    const std::string raw_why = raw_importer.GetErrorString();
    const bool faceless = raw_why.find("mNumMeshes is 0") != std::string::npos ||
                          raw_why.find("contains no faces") != std::string::npos;
    if ((raw != nullptr && !has_faces(*raw)) || (raw == nullptr && faceless)) {
      throw InputError(name + ": no triangles (only points/lines or empty)");
    }
    throw InputError(name + ": assimp cannot read it: " + why);
  }

  TriangleMesh raw;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    if (am == nullptr || (am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0) continue;
    const auto base = static_cast<std::uint32_t>(raw.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      raw.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;  // leftovers of a mixed mesh
      raw.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  // Indices are checked before any vertex is looked up through them.
  validate_mesh(raw, name);
  return raw;
}

namespace {
void check_transform(const MeshTransform& transform, const std::string& name) {
  if (!transform.scale.allFinite() || (transform.scale.array() <= 0.0).any()) {
    throw InputError(name + ": scale " + format_point(transform.scale) + " must be > 0");
  }
  if (!transform.rotation_deg.allFinite() || !transform.translation_m.allFinite()) {
    throw InputError(name + ": rotation/translation must be finite");
  }
}
}  // namespace

TriangleMesh prepare_mesh(TriangleMesh raw, const MeshTransform& transform, const std::string& name,
                          MeshLoadStats& stats) {
  check_transform(transform, name);
  stats.input_triangles = raw.triangles.size();
  raw.transform(mesh_transform_matrix(transform), transform.translation_m);
  validate_mesh(raw, name);  // scale or translation may push vertices out of range

  TriangleMesh mesh = weld_and_clean(raw, stats);
  if (mesh.empty()) {
    throw InputError(name + ": no triangles with non-zero area (" +
                     std::to_string(stats.degenerate_dropped) + " degenerate ones dropped)");
  }
  return mesh;
}

TriangleMesh load_mesh_file(const fs::path& file, const MeshTransform& transform,
                            MeshLoadStats& stats) {
  const std::string name = file.string();
  check_transform(transform, name);  // before the file is read
  return prepare_mesh(read_mesh_triangles(file, files::Reach::of_file(file), name), transform, name,
                      stats);
}

}  // namespace groundstar::worlds
