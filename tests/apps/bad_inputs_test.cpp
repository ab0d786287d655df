// The bad-input catalogue (tests/data/bad/cases.json): every case runs the groundstar binary
// under a time bound (and, outside the sanitizers, a memory cap) and must exit with its code,
// print one clear line naming the problem and leave no output file behind (exit 2, no path,
// may write a complete no_path plan). Cases that exit 0 are controls: they must write their
// output. Every case also must change no input and print or write no byte of the files
// outside its world ({outside}, which hostile inputs try to reach).

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/test_util.hpp"

namespace {

namespace fs = std::filesystem;

struct BadCase {
  std::string name, args, message, generate;
  // Output files under {tmp} that must exist, each with these top-level fields:
  // {"out.json": {"status": "no_path"}}.
  nlohmann::json json;
  int exit = 1;
  int timeout_s = 20;
  int memory_mb = 4096;  // virtual memory cap outside the sanitizers
};

// In every file of {outside}: no output, message or log may ever hold it.
constexpr const char* kOutsideMarker = "GS-OUTSIDE-5e1f-do-not-read";

// gtest prints parameters on failure; the name says which file to look at.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

const fs::path kBadDir = fs::path(GS_TEST_DATA_DIR) / "bad";

std::vector<BadCase> load_cases() {
  std::ifstream in(kBadDir / "cases.json");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  std::vector<BadCase> cases;
  if (!j.is_object() || !j.contains("cases")) return cases;  // BadInputs.ManifestLoads fails
  for (const auto& c : j["cases"]) {
    BadCase b;
    b.name = c.at("name").get<std::string>();
    b.args = c.at("args").get<std::string>();
    b.exit = c.at("exit").get<int>();
    b.message = c.value("message", "");
    b.generate = c.value("generate", "");
    b.timeout_s = c.value("timeout_s", 20);
    b.memory_mb = c.value("memory_mb", 4096);
    b.json = c.value("json", nlohmann::json::object());
    cases.push_back(std::move(b));
  }
  return cases;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) {
    s.replace(p, from.size(), to);
  }
  return s;
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

const char* const kTriangleObj = "v 0 0 0\nv 4 0 0\nv 4 4 0\nv 0 4 0\nf 1 2 3\nf 1 3 4\n";

// A glTF of one triangle whose buffer is the file `uri` (12 floats and 3 indices).
std::string gltf_with_buffer(const std::string& uri) {
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
 "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
 "buffers": [{"uri": ")" +
         uri + R"(", "byteLength": 36}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                "min": [0, 0, 0], "max": [1, 1, 0]}]})";
}

// The files outside the world: each holds the marker, as text a parser would echo.
void make_outside(const fs::path& outside) {
  fs::create_directories(outside);
  const std::string m = kOutsideMarker;
  write_text(outside / "secret.txt", m + "\n" + m + " " + m + "\n");
  write_text(outside / "secret.yaml", m + "\n");
  write_text(outside / "secret.bin", m + m + m);  // 36 bytes and more: a glTF buffer
  write_text(outside / "cube.obj", "# " + m + "\n" + kTriangleObj);
  write_text(outside / "scene.yaml",
             "# " + m + "\nmap: {resolution_m: 0.5}\nfloor: true\nmeshes: [{file: cube.obj}]\n");
}

const char* const kTinyScene =
    "map: {resolution_m: 0.1, size_cells: [40, 20, 10]}\nfloor: true\n"
    "start_m: [0.5, 1, 0]\ngoal_m: [3.5, 1, 0]\n";

// Inputs too large to commit or that git cannot hold (FIFOs, links, loops).
void generate(const std::string& what, const fs::path& dir) {
  if (what == "duplicates") {
    // 10^6 vertex lines that repeat the four corners of a 4 m square, and 5 * 10^5
    // triangles, every one a copy of one of the square's two halves.
    std::ofstream out(dir / "duplicates.obj");
    const char* corners[] = {"0 0 0", "4 0 0", "4 4 0", "0 4 0"};
    constexpr int kVertices = 1000000;
    std::string text;
    text.reserve(25u * kVertices);
    for (int i = 0; i < kVertices; ++i) text += std::string("v ") + corners[i % 4] + "\n";
    for (int i = 1; i <= kVertices; i += 4) {
      text += "f " + std::to_string(i) + " " + std::to_string(i + 1) + " " + std::to_string(i + 2) +
              "\nf " + std::to_string(i) + " " + std::to_string(i + 2) + " " +
              std::to_string(i + 3) + "\n";
    }
    out << text;
  } else if (what == "reach") {
    // Files that try to read outside their folder: ../, absolute paths, links.
    const fs::path outside = dir.parent_path() / "outside";
    write_text(dir / "escape.gltf", gltf_with_buffer("../outside/secret.bin"));
    write_text(dir / "escape_deep.gltf", gltf_with_buffer("../../../../../../../../../../.." +
                                                          outside.string() + "/secret.bin"));
    write_text(dir / "escape_mtl.obj",
               std::string("mtllib ../outside/secret.txt\n") + kTriangleObj);
    write_text(dir / "scene_vehicle_outside.yaml",
               std::string(kTinyScene) + "vehicle: ../outside/secret.yaml\n");
    write_text(dir / "scene_mesh_outside.yaml",
               std::string(kTinyScene) + "meshes: [{file: ../outside/cube.obj}]\n");
    write_text(dir / "scene_mesh_absolute.yaml", std::string(kTinyScene) + "meshes: [{file: " +
                                                     (outside / "cube.obj").string() + "}]\n");
    fs::create_symlink(outside / "cube.obj", dir / "link.obj");
    write_text(dir / "scene_mesh_link.yaml",
               std::string(kTinyScene) + "meshes: [{file: link.obj}]\n");
    write_text(dir / "sweep_scene_outside.yaml",
               "scenes: [../outside/scene.yaml]\nvehicles: [ugv-small]\nsim: false\n");
    write_text(dir / "sweep_vehicle_outside.yaml",
               "scenes: [step:0.05]\nvehicles: [../outside/secret.yaml]\nsim: false\n");
    // A plan and a replay from elsewhere naming a scene outside their folder.
    const auto with_scene = [&](const fs::path& from, const fs::path& to) {
      std::ifstream in(from, std::ios::binary);
      std::string text((std::istreambuf_iterator<char>(in)), {});
      const std::string old = "\"builtin:step:0.05\"";
      const auto at = text.find(old);
      ASSERT_NE(at, std::string::npos) << from;
      text.replace(at, old.size(), "\"" + (outside / "scene.yaml").string() + "\"");
      write_text(to, text);
    };
    with_scene(kBadDir / "plan_minimal_ok.json", dir / "plan_outside_scene.json");
    with_scene(kBadDir / "replay_minimal_ok.jsonl", dir / "replay_outside_scene.jsonl");
    // Inside the world, but a text file no vehicle: 10 MB on one line, then more lines.
    std::string big(10u << 20, 'x');
    write_text(dir / "big_vehicle.yaml", big + "\n" + big.substr(0, 1000) + "\n");
    write_text(dir / "scene_big_vehicle.yaml",
               std::string(kTinyScene) + "vehicle: big_vehicle.yaml\n");
  } else if (what == "special") {
    // FIFOs (a read would block for ever), a symlink loop, a directory.
    for (const char* f : {"fifo.obj", "fifo.yaml", "fifo.json", "fifo.mtl", "fifo.bin",
                          "fifo_vehicle.yaml", "fifo.jsonl"}) {
      ASSERT_EQ(::mkfifo((dir / f).c_str(), 0600), 0) << f;
    }
    write_text(dir / "fifo_mtl.obj", std::string("mtllib fifo.mtl\n") + kTriangleObj);
    write_text(dir / "fifo_buffer.gltf", gltf_with_buffer("fifo.bin"));
    write_text(dir / "scene_fifo_mesh.yaml",
               std::string(kTinyScene) + "meshes: [{file: fifo.obj}]\n");
    write_text(dir / "scene_fifo_vehicle.yaml",
               std::string(kTinyScene) + "vehicle: fifo_vehicle.yaml\n");
    fs::create_symlink("loop.obj", dir / "loop.obj");
    fs::create_symlink("loop.yaml", dir / "loop.yaml");
    fs::create_directories(dir / "folder.yaml");
    write_text(dir / "scene_loop_mesh.yaml",
               std::string(kTinyScene) + "meshes: [{file: loop.obj}]\n");
  } else if (what == "clobber") {
    // Inputs a run must not write over, and folders a sweep must not write into.
    write_text(dir / "s.yaml", kTinyScene);
    fs::copy_file(kBadDir / "plan_minimal_ok.json", dir / "p.json");
    fs::copy_file(kBadDir / "replay_minimal_ok.jsonl", dir / "r.jsonl");
    fs::create_symlink("s.yaml", dir / "s_link.yaml");
    write_text(dir / "mesh.obj", kTriangleObj);
    write_text(dir / "scene_mesh.yaml", std::string(kTinyScene) + "meshes: [{file: mesh.obj}]\n");
    fs::create_directories(dir / "notempty");
    write_text(dir / "notempty" / "thesis.tex", "keep me\n");
    fs::create_directories(dir / "othersweep");
    write_text(dir / "othersweep" / "sweep.json",
               R"({"format": "groundstar.sweep", "version": 1, "name": "other", "sim": false,)"
               R"( "cases": []})");
  } else if (what == "counts") {
    // Counts far beyond real use.
    const std::string vehicle =
        "name: many\ndrive: skid_steer\nlimits: {max_step_m: 0.05, max_slope_deg: 30, "
        "clearance_m: 0.3}\nwheels: {count: ";
    write_text(dir / "wheels_100000.yaml", vehicle + "100000}\n");
    write_text(dir / "wheels_1000.yaml", vehicle + "1000}\n");
    write_text(dir / "wheel_1e9.yaml", vehicle + "4, radius_m: 1e9}\n");
    std::string alphas, steps;
    for (int i = 0; i < 1000; ++i) {
      alphas += (i ? ", " : "") + std::to_string(i);
      steps += (i ? ", " : "") + std::to_string(0.01 + 0.0001 * i);
    }
    write_text(dir / "sweep_million.yaml",
               "scenes: [step:0.05]\nvehicles: [ugv-small]\nsim: false\n"
               "planner: {alpha: [" +
                   alphas + "], max_step_m: [" + steps + "]}\n");
    // 20 aliases of one mesh: read once.
    std::string scene = std::string(kTinyScene) +
                        "meshes:\n  - &m {file: mesh.obj, translation_m: [0.2, 0.2, 0]}\n";
    for (int i = 0; i < 20; ++i) scene += "  - *m\n";
    write_text(dir / "mesh.obj", kTriangleObj);
    write_text(dir / "scene_aliases.yaml", scene);
  } else if (what == "nan") {
    write_text(dir / "nan_y.obj", "v 0 nan 0\nv 4 0 0\nv 4 4 0\nv 0 4 0\nf 1 2 3\nf 1 3 4\n");
    write_text(dir / "nan_z.obj", "v 0 0 0\nv 4 0 nan\nv 4 4 0\nv 0 4 0\nf 1 2 3\nf 1 3 4\n");
    // Binary STL: 80-byte header, count, then normal + 3 vertices + attribute per triangle.
    std::string stl(80, ' ');
    const auto put_u32 = [&](std::uint32_t v) { stl.append(reinterpret_cast<char*>(&v), 4); };
    const auto put_f = [&](float v) { stl.append(reinterpret_cast<char*>(&v), 4); };
    put_u32(2);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float tris[2][9] = {{0, 0, 0, 4, 0, 0, 4, 4, nan}, {0, 0, 0, 4, 4, 0, 0, 4, 0}};
    for (const auto& t : tris) {
      for (int k = 0; k < 3; ++k) put_f(0);
      for (float v : t) put_f(v);
      stl.append(2, '\0');
    }
    write_text(dir / "nan_z.stl", stl);
  } else {
    FAIL() << "unknown generator '" << what << "'";
  }
}

// Every regular file under `dir` and its contents' hash: what must not change. Special
// files (FIFOs) are never opened.
std::vector<std::pair<std::string, std::size_t>> snapshot(const fs::path& dir) {
  std::vector<std::pair<std::string, std::size_t>> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (!it->is_regular_file(ec) || it->is_symlink(ec)) continue;
    std::ifstream in(it->path(), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    files.emplace_back(fs::relative(it->path(), dir).string(), std::hash<std::string>{}(text));
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool under_sanitizer() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#else
  return false;
#endif
}

std::vector<std::string> files_under(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_directory()) files.push_back(fs::relative(e.path(), dir).string());
  }
  return files;
}

class BadInputs : public ::groundstar::testing::TempDirTest,
                  public ::testing::WithParamInterface<BadCase> {};

TEST(BadInputsManifest, Loads) {
  const auto cases = load_cases();
  EXPECT_GE(cases.size(), 100u) << "tests/data/bad/cases.json missing or malformed";
  for (const auto& c : cases) {
    EXPECT_TRUE(c.exit == 0 || c.exit == 1 || c.exit == 2) << c.name;
    EXPECT_TRUE(c.exit == 0 || !c.message.empty()) << c.name << ": an error case needs a message";
  }
}

TEST_P(BadInputs, FailsCleanly) {
  const BadCase& c = GetParam();
  const fs::path out = dir_ / "out";
  const fs::path gen = dir_ / "gen";
  const fs::path outside = dir_ / "outside";
  fs::create_directories(out);
  fs::create_directories(gen);
  make_outside(outside);
  if (!c.generate.empty()) {
    generate(c.generate, gen);
    if (HasFatalFailure()) return;
  }
  std::string args = replace_all(c.args, "{bad}", kBadDir.string());
  args = replace_all(args, "{tmp}", out.string());
  args = replace_all(args, "{gen}", gen.string());
  args = replace_all(args, "{outside}", outside.string());
  const auto inputs_before = snapshot(kBadDir), gen_before = snapshot(gen),
             outside_before = snapshot(outside);

  // Under ASan, assimp's one known leak (tests/lsan.supp) is ignored, also when this binary is
  // run directly rather than through `make test-asan`, which sets the same LSAN_OPTIONS.
  const std::string lsan =
      std::getenv("LSAN_OPTIONS") != nullptr
          ? std::string()
          : "LSAN_OPTIONS=suppressions=" + (kBadDir / ".." / ".." / "lsan.supp").string() + " ";
  // ASan reserves terabytes of address space, so under it the cap is ASan's own on resident
  // memory (three times as much: its shadow and quarantine), elsewhere one on address space.
  const char* asan_env = std::getenv("ASAN_OPTIONS");
  const std::string cap =
      under_sanitizer()
          ? "ASAN_OPTIONS='" +
                (asan_env != nullptr && *asan_env ? std::string(asan_env) + ":" : std::string()) +
                "hard_rss_limit_mb=" + std::to_string(3 * c.memory_mb) + "' "
          : "ulimit -v " + std::to_string(c.memory_mb * 1024) + "; ";
  const auto r = ::groundstar::testing::run_cli_prefixed(
      cap + lsan + "timeout -k 5 " + std::to_string(c.timeout_s) + " ", args);
  ASSERT_NE(r.code, 124) << c.name << ": timed out after " << c.timeout_s << " s\n" << r.out;
  ASSERT_EQ(r.code, c.exit) << c.name << ": groundstar " << args << "\n" << r.out;
  if (!c.message.empty()) {
    EXPECT_NE(r.out.find(c.message), std::string::npos)
        << c.name << ": expected \"" << c.message << "\" in:\n"
        << r.out;
  }
  EXPECT_EQ(snapshot(kBadDir), inputs_before) << c.name << ": changed a file in tests/data/bad";
  EXPECT_EQ(snapshot(gen), gen_before) << c.name << ": changed a generated input";
  EXPECT_EQ(snapshot(outside), outside_before) << c.name << ": changed a file outside the world";
  EXPECT_EQ(r.out.find(kOutsideMarker), std::string::npos)
      << c.name << ": printed bytes of a file outside the world:\n"
      << r.out.substr(0, 2000);
  const auto left = files_under(out);
  for (const auto& f : left) {
    std::ifstream in(out / f, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(text.find(kOutsideMarker), std::string::npos)
        << c.name << ": " << f << " holds bytes of a file outside the world";
  }
  for (const auto& [file, fields] : c.json.items()) {
    std::ifstream in(out / file);
    const auto j = nlohmann::json::parse(in, nullptr, false);
    ASSERT_TRUE(j.is_object()) << c.name << ": " << file << " missing or not a JSON object";
    for (const auto& [key, value] : fields.items()) {
      EXPECT_EQ(j.value(key, nlohmann::json()), value) << c.name << ": " << file << " " << key;
    }
  }
  if (c.exit == 0) {
    EXPECT_FALSE(left.empty()) << c.name << ": exit 0 but no output written";
    return;
  }
  if (c.exit == 2) {
    // No path is an answer: a plan file saying so is complete output, not a partial one.
    for (const auto& f : left) {
      std::ifstream in(out / f);
      const auto j = nlohmann::json::parse(in, nullptr, false);
      EXPECT_TRUE(j.is_object() && j.value("status", "") == "no_path") << c.name << ": " << f;
    }
  } else {
    EXPECT_TRUE(left.empty()) << c.name << ": left " << left.front() << " behind";
  }
  if (c.exit == 1) {
    // One line, "error: ...": no sanitizer report, no stack trace, no second message.
    EXPECT_EQ(r.out.rfind("error: ", 0), 0u) << c.name << ":\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << c.name << ":\n"
                                                               << r.out.substr(0, 2000);
    EXPECT_LE(r.out.size(), 1500u) << c.name << ": a message, not a file:\n"
                                   << r.out.substr(0, 2000);
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInputs, ::testing::ValuesIn(load_cases()),
                         [](const ::testing::TestParamInfo<BadCase>& param_info) {
                           std::string n = param_info.param.name;
                           for (char& ch : n) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return n;
                         });

}  // namespace
