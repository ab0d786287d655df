#include "groundstar/common/progress.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace groundstar {
namespace {

// A tmpfile() that the test reads back; it is not a terminal, so output is plain lines.
class ProgressOutput : public ::testing::Test {
 protected:
  void SetUp() override {
    file_ = std::tmpfile();
    ASSERT_NE(file_, nullptr);
  }
  void TearDown() override {
    if (file_) std::fclose(file_);
  }

  Progress::Options options(double delay_s) const {
    Progress::Options o;
    o.delay_s = delay_s;
    o.out = file_;
    return o;
  }

  std::string text() const {
    std::fflush(file_);
    std::rewind(file_);
    std::string s;
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, file_)) > 0) s.append(buf, n);
    return s;
  }

  std::FILE* file_ = nullptr;
};

std::size_t lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

TEST_F(ProgressOutput, NoDelayPrintsTheStageAndTheDoneLine) {
  {
    Progress p(options(0.0));
    p.begin("voxelise", 4000, "rows");
    p.advance(1800);
    p.end();
  }
  const std::string s = text();
  EXPECT_NE(s.find("voxelise  45% (1800/4000 rows) "), std::string::npos) << s;
  EXPECT_NE(s.find(" s left\n"), std::string::npos) << s;
  EXPECT_NE(s.find(" rows/s, ~"), std::string::npos) << "the rate so far: " << s;
  EXPECT_NE(s.find("voxelise: done in "), std::string::npos) << s;
  EXPECT_EQ(s.find('\r'), std::string::npos) << "no carriage returns off a terminal: " << s;
  EXPECT_EQ(lines(s), 2u) << s;
}

TEST_F(ProgressOutput, UnknownTotalShowsACountWithUnits) {
  Progress p(options(0.0));
  p.begin("search", 0);
  p.advance(1'234'567);
  p.end();
  const std::string s = text();
  EXPECT_EQ(s.rfind("search 1.2 M units, ", 0), 0u) << s;
  EXPECT_NE(s.find("search: done in "), std::string::npos) << s;
}

TEST_F(ProgressOutput, OffATerminalUpdatesAreAtLeastTwoSecondsApart) {
  Progress::Options o = options(0.0);
  o.interval_s = 0.0;
  Progress p(o);
  p.begin("drape", 100'000, "cells");
  for (int i = 0; i < 100'000; ++i) p.advance();
  p.end();
  const std::string s = text();
  EXPECT_EQ(lines(s), 2u) << s;  // the first update and the done line
}

TEST_F(ProgressOutput, StageShorterThanTheDelayPrintsNothing) {
  Progress p(options(1e6));
  p.begin("voxelise", 4000, "rows");
  for (int i = 0; i < 4000; ++i) p.advance();
  EXPECT_EQ(p.done(), 4000u);
  p.end();
  EXPECT_EQ(text(), "");
}

TEST_F(ProgressOutput, DisabledPrintsNothingAndCountsNothing) {
  Progress::Options o = options(0.0);
  o.enabled = false;
  Progress p(o);
  EXPECT_FALSE(p.enabled());
  p.begin("voxelise", 4000, "rows");
  p.advance(1800);
  EXPECT_EQ(p.done(), 0u);
  p.end();
  EXPECT_EQ(text(), "");
}

TEST(Progress, NoOutputStreamIsDisabled) {
  Progress::Options o;
  o.out = nullptr;
  Progress p(o);
  EXPECT_FALSE(p.enabled());
  p.begin("x", 1);
  p.advance();
  p.end();
}

TEST_F(ProgressOutput, BeginEndsThePreviousStageAndResetsTheCount) {
  Progress p(options(0.0));
  p.begin("first", 10);
  p.advance(3);
  p.begin("second", 10);
  EXPECT_EQ(p.done(), 0u);
  p.advance(4);
  EXPECT_EQ(p.done(), 4u);
  const std::string s = text();
  EXPECT_NE(s.find("first: done in "), std::string::npos) << s;
  EXPECT_EQ(s.find("second: done in "), std::string::npos) << s;
}

TEST_F(ProgressOutput, DestructorEndsTheOpenStage) {
  {
    Progress p(options(0.0));
    p.begin("plan", 2);
    p.advance();
  }
  EXPECT_NE(text().find("plan: done in "), std::string::npos);
}

TEST_F(ProgressOutput, AdvanceFromFourThreadsSumsExactly) {
  for (const double delay : {0.0, 1e6}) {
    Progress p(options(delay));
    p.begin("count", 4'000'000);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&p] {
        for (int i = 0; i < 1'000'000; ++i) p.advance();
      });
    }
    for (std::thread& t : threads) t.join();
    EXPECT_EQ(p.done(), 4'000'000u) << "delay " << delay;
    p.end();
  }
  const std::string s = text();
  EXPECT_NE(s.find("count: done in "), std::string::npos) << s;
  // Every line is whole: lines printed by different threads never interleave.
  std::size_t start = 0;
  while (start < s.size()) {
    const std::size_t end = s.find('\n', start);
    ASSERT_NE(end, std::string::npos) << s;
    const std::string line = s.substr(start, end - start);
    EXPECT_EQ(line.rfind("count", 0), 0u) << line;
    EXPECT_EQ(line.find("count", 1), std::string::npos) << line;
    start = end + 1;
  }
}

TEST(ProgressStage, NullProgressPrintsNothing) {
  ::testing::internal::CaptureStderr();
  {
    ProgressStage stage(nullptr, "voxelise", 10, "rows");
    stage.advance();
    stage.advance(5);
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST_F(ProgressOutput, StageBeginsAndEndsWithItsScope) {
  Progress p(options(0.0));
  {
    ProgressStage stage(&p, "voxelise", 10, "rows");
    stage.advance(4);
    EXPECT_EQ(p.done(), 4u);
  }
  EXPECT_NE(text().find("voxelise: done in "), std::string::npos);
}

// On a terminal the line is rewritten in place and cleared before the done line.
TEST(Progress, TerminalRewritesOneLine) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) {
    if (master >= 0) close(master);
    GTEST_SKIP() << "no pseudo-terminals here";
  }
  const int slave = open(ptsname(master), O_RDWR | O_NOCTTY);
  ASSERT_GE(slave, 0);
  std::FILE* out = fdopen(slave, "w");
  ASSERT_NE(out, nullptr);
  {
    Progress::Options o;
    o.delay_s = 0.0;
    o.out = out;
    Progress p(o);
    p.begin("voxelise", 4000, "rows");
    p.advance(1800);
    p.end();
  }
  std::fclose(out);

  std::string s;
  char buf[1024];
  pollfd pfd{master, POLLIN, 0};
  while (s.find("done in") == std::string::npos || s.back() != '\n') {
    if (poll(&pfd, 1, 5000) <= 0) break;
    const ssize_t n = read(master, buf, sizeof buf);
    if (n <= 0) break;
    s.append(buf, static_cast<std::size_t>(n));
  }
  close(master);
  EXPECT_EQ(s.rfind("\rvoxelise  45% (1800/4000 rows) ", 0), 0u) << s;
  const std::size_t done = s.find("voxelise: done in ");
  ASSERT_NE(done, std::string::npos) << s;
  // The progress line was blanked: the done line starts after "\r   ...   \r".
  EXPECT_EQ(s[done - 1], '\r') << s;
  EXPECT_EQ(s[done - 2], ' ') << s;
}

}  // namespace
}  // namespace groundstar
