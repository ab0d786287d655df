// common/files: what is at a path, a world's reach, one-line echoes; temp_files: cleanup of
// a dead run's temporary files.

#include "groundstar/common/files.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "groundstar/common/temp_files.hpp"
#include "support/test_util.hpp"

namespace groundstar::files {
namespace {

namespace fs = std::filesystem;
using ::groundstar::testing::FailsWith;

class Files : public ::groundstar::testing::TempDirTest {};

TEST_F(Files, SaysWhatIsThereWithoutOpeningIt) {
  EXPECT_EQ(why_unreadable(write("a.txt", "x")), "");
  EXPECT_EQ(why_unreadable(dir_ / "missing"), "no such file");
  EXPECT_EQ(why_unreadable(dir_), "it is a directory");
  ASSERT_EQ(::mkfifo((dir_ / "fifo").c_str(), 0600), 0);
  EXPECT_EQ(why_unreadable(dir_ / "fifo"), "it is a FIFO");  // returns: nothing opened it
  fs::create_symlink("loop", dir_ / "loop");
  EXPECT_EQ(why_unreadable(dir_ / "loop"), "a symlink loop");
  EXPECT_EQ(why_unreadable(dir_ / "a.txt" / "b"), "a part of the path is not a directory");
  EXPECT_EQ(why_unreadable("/dev/null"), "it is a device");
}

TEST_F(Files, ReadsWholeFilesUnderTheirLimitOnly) {
  const fs::path f = write("a.yaml", "0123456789");
  EXPECT_EQ(read_input_file(f, 10, "a.yaml"), "0123456789");
  EXPECT_TRUE(FailsWith([&] { (void)read_input_file(f, 9, "a.yaml"); },
                        {"a.yaml: file is 10 bytes, over the limit of 9"}));
  ASSERT_EQ(::mkfifo((dir_ / "f.yaml").c_str(), 0600), 0);
  EXPECT_TRUE(FailsWith([&] { (void)read_input_file(dir_ / "f.yaml", 100, "f.yaml"); },
                        {"f.yaml: cannot open file (it is a FIFO)"}));
  EXPECT_TRUE(FailsWith([&] { (void)check_input_file(dir_, 100, "d"); },
                        {"d: cannot open file (it is a directory)"}));
}

TEST_F(Files, AReachHoldsItsFoldersAndNothingOutsideThem) {
  fs::create_directories(dir_ / "world" / "meshes");
  fs::create_directories(dir_ / "other");
  const fs::path scene = write("world/scene.yaml", "");
  const Reach reach = Reach::of_file(scene);
  EXPECT_TRUE(reach.contains(dir_ / "world" / "meshes" / "a.obj"));  // need not exist
  EXPECT_TRUE(reach.contains(dir_ / "world" / "meshes" / ".." / "b.obj"));
  EXPECT_FALSE(reach.contains(dir_ / "world" / ".." / "other" / "c.obj"));
  EXPECT_FALSE(reach.contains(dir_ / "worldly" / "c.obj"));  // a prefix of the name is not inside
  EXPECT_FALSE(reach.contains("/etc/hostname"));
  // Links are followed: one pointing out is outside, one pointing in is inside.
  fs::create_symlink(dir_ / "other", dir_ / "world" / "out");
  fs::create_symlink(dir_ / "world" / "meshes", dir_ / "other" / "in");
  EXPECT_FALSE(reach.contains(dir_ / "world" / "out" / "c.obj"));
  EXPECT_TRUE(reach.contains(dir_ / "other" / "in" / "a.obj"));
  EXPECT_EQ(reach.resolve(scene, "meshes/a.obj", "s: field 'f'"), dir_ / "world" / "meshes/a.obj");
  EXPECT_TRUE(FailsWith(
      [&] { reach.resolve(scene, "../other/c.obj", "s: field 'f'"); },
      {"s: field 'f' = '../other/c.obj': outside the folders this file may read", "--allow-dir"}));
  const Reach wider = Reach::of_file(scene, {dir_ / "other"});
  EXPECT_TRUE(wider.contains(dir_ / "other" / "c.obj"));
  EXPECT_FALSE(Reach().contains(dir_ / "world" / "scene.yaml"));  // no folder at all
}

TEST(Echo, OneLineAtMostTheLimit) {
  EXPECT_EQ(echo("plain"), "plain");
  EXPECT_EQ(echo("a\nb\tc\r\x01"), "a\\nb\\tc\\r\\x01");
  const std::string long_text(10'000'000, 'x');
  const std::string e = echo(long_text);
  EXPECT_EQ(e.size(), 80u);
  EXPECT_TRUE(e.ends_with("..."));
  EXPECT_EQ(echo(std::string(80, 'y')), std::string(80, 'y'));  // exactly the limit: whole
  // A cut never splits a UTF-8 character.
  std::string accents;
  for (int i = 0; i < 60; ++i) accents += "\xc3\xa9";  // é
  const std::string cut = echo(accents, 21);
  EXPECT_EQ(cut.size() % 2, 1u) << cut;  // whole two-byte characters plus "..."
}

TEST(JsonParseError, KeepsThePositionDropsTheIdAndTheText) {
  EXPECT_EQ(json_parse_error("[json.exception.parse_error.101] parse error at line 2, column 5: "
                             "syntax error while parsing value - invalid literal; last read: "
                             "'secret'"),
            "parse error at line 2, column 5: syntax error while parsing value - invalid literal");
}

TEST_F(Files, StaleTemporaryFilesOfDeadRunsAreRemoved) {
  // A process that has ended: its pid is free (and not reused within this test).
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);
  const fs::path out = dir_ / "plan.json";
  const fs::path stale = out.string() + ".tmp." + std::to_string(child);
  const fs::path live = out.string() + ".tmp." + std::to_string(::getpid());
  const fs::path other = dir_ / "plan.json.tmp.notapid";
  for (const auto& p : {stale, live, other}) std::ofstream(p) << "x";
  remove_stale_temp_files(out);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));   // this process still runs
  EXPECT_TRUE(fs::exists(other));  // not a name groundstar makes
  EXPECT_EQ(temp_path_for(out), live);
}

}  // namespace
}  // namespace groundstar::files
