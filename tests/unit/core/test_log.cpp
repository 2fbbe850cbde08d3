// Progress written to a file or a pipe (core/log.hpp): plain lines at the set interval, so a
// workflow's log shows how far a long run is; nothing at the end, nothing below level info.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "core/log.hpp"

using namespace shard;

namespace {

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

}  // namespace

// ctest gives the test a pipe for stderr, as Snakemake gives a tool its log file.
TEST(Progress, WritesPlainLinesToALogFile) {
  testing::internal::CaptureStderr();
  {
    log::Progress progress("shard-impact", 2.0, std::chrono::milliseconds(0));
    progress.update(0.5, "step 10");
    progress.update(1.5, "step 30");
  }
  std::string text = testing::internal::GetCapturedStderr();
  EXPECT_EQ(count(text, "\n"), 2) << text;
  EXPECT_EQ(count(text, "\033"), 0) << "no terminal control in a log: " << text;
  EXPECT_NE(text.find("shard-impact  25.0 %"), std::string::npos) << text;
  EXPECT_NE(text.find("shard-impact  75.0 %"), std::string::npos) << text;
  EXPECT_NE(text.find("step 30\n"), std::string::npos) << text;
}

TEST(Progress, WritesNothingBeforeItsIntervalNorBelowLevelInfo) {
  testing::internal::CaptureStderr();
  {
    log::Progress progress("run", 1.0);  // a line a minute
    progress.update(0.5);
  }
  log::set_level(log::Level::warning);
  {
    log::Progress progress("run", 1.0, std::chrono::milliseconds(0));
    progress.update(0.5);
  }
  log::set_level(log::Level::info);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}
