// The bad-input catalogue (tests/data/bad/cases.json): every case runs the groundstar binary
// under a time bound and must exit with its code, print one clear line naming the problem and
// leave no output file behind (exit 2, no path, may write a complete no_path plan). Cases
// that exit 0 are controls: they must write their output.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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
  int exit = 1;
  int timeout_s = 20;
};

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

// Inputs too large to commit. "duplicates": 10^6 vertex lines that repeat the four corners of
// a 4 m square, and 5 * 10^5 triangles, every one a copy of one of the square's two halves.
void generate(const std::string& what, const fs::path& dir) {
  ASSERT_EQ(what, "duplicates") << "unknown generator";
  std::ofstream out(dir / "duplicates.obj");
  const char* corners[] = {"0 0 0", "4 0 0", "4 4 0", "0 4 0"};
  constexpr int kVertices = 1000000;
  std::string text;
  text.reserve(25u * kVertices);
  for (int i = 0; i < kVertices; ++i) text += std::string("v ") + corners[i % 4] + "\n";
  for (int i = 1; i <= kVertices; i += 4) {
    text += "f " + std::to_string(i) + " " + std::to_string(i + 1) + " " + std::to_string(i + 2) +
            "\nf " + std::to_string(i) + " " + std::to_string(i + 2) + " " + std::to_string(i + 3) +
            "\n";
  }
  out << text;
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
  fs::create_directories(out);
  fs::create_directories(gen);
  if (!c.generate.empty()) {
    generate(c.generate, gen);
    if (HasFatalFailure()) return;
  }
  std::string args = replace_all(c.args, "{bad}", kBadDir.string());
  args = replace_all(args, "{tmp}", out.string());
  args = replace_all(args, "{gen}", gen.string());

  // Under ASan, assimp's one known leak (tests/lsan.supp) is ignored, also when this binary is
  // run directly rather than through `make test-asan`, which sets the same LSAN_OPTIONS.
  const std::string lsan =
      std::getenv("LSAN_OPTIONS") != nullptr
          ? std::string()
          : "LSAN_OPTIONS=suppressions=" + (kBadDir / ".." / ".." / "lsan.supp").string() + " ";
  const auto r = ::groundstar::testing::run_cli_prefixed(
      lsan + "timeout -k 5 " + std::to_string(c.timeout_s) + " ", args);
  ASSERT_NE(r.code, 124) << c.name << ": timed out after " << c.timeout_s << " s\n" << r.out;
  ASSERT_EQ(r.code, c.exit) << c.name << ": groundstar " << args << "\n" << r.out;
  if (!c.message.empty()) {
    EXPECT_NE(r.out.find(c.message), std::string::npos)
        << c.name << ": expected \"" << c.message << "\" in:\n"
        << r.out;
  }
  const auto left = files_under(out);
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
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << c.name << ":\n" << r.out;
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
