// The long commands' progress line (src/cli/progress.hpp): on a terminal one line updated in place
// with N of M, the unit and the percentage, ended before the command's summary (which was glued to
// it: "40/40simulated ..."); elsewhere plain lines, at most one per period.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli/progress.hpp"

namespace glassfuse::cli {
namespace {

// What `body` writes on stderr.
template <class Body>
std::string stderr_of(Body body) {
  const std::string path = (std::filesystem::path(::testing::TempDir()) / ("progress_" + std::to_string(::getpid()))).string();
  std::fflush(stderr);
  const int saved = ::dup(STDERR_FILENO);
  FILE* file = std::fopen(path.c_str(), "w");
  ::dup2(::fileno(file), STDERR_FILENO);
  body();
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  std::fclose(file);
  std::stringstream text;
  text << std::ifstream(path).rdbuf();
  return text.str();
}

TEST(Progress, OnATerminalOneUpdatingLineEndedBeforeTheSummary) {
  const std::string said = stderr_of([] {
    ProgressBar bar("process", "frames", true);
    for (size_t i = 1; i <= 4; ++i) bar(i, 4);
    std::fprintf(stderr, "processed 4 frames\n");
  });
  EXPECT_NE(said.find("\rprocess ["), std::string::npos) << said;
  EXPECT_NE(said.find("1/4 frames   25 %"), std::string::npos) << said;
  EXPECT_NE(said.find("4/4 frames  100 %"), std::string::npos) << said;
  EXPECT_NE(said.find("\nprocessed 4 frames\n"), std::string::npos) << "the summary on a line of its own: " << said;
  EXPECT_EQ(said.find("\n"), said.find("\nprocessed")) << "one line, updated in place: " << said;
}

TEST(Progress, ElsewherePlainLinesAtMostOncePerPeriod) {
  std::string said = stderr_of([] {
    ProgressBar bar("import", "", false, 3600);
    bar.fraction(0.5);
    bar.fraction(1.0);
  });
  EXPECT_EQ(said, "") << "a short run prints nothing";
  said = stderr_of([] {
    ProgressBar bar("eval", "rows", false, 0);
    bar(1, 3);
    bar(3, 3);
  });
  EXPECT_NE(said.find("eval: 1/3 rows  33 %\n"), std::string::npos) << said;
  EXPECT_NE(said.find("eval: 3/3 rows  100 %"), std::string::npos) << said;
  EXPECT_EQ(said.find('\r'), std::string::npos) << "no carriage returns in a log: " << said;
}

}  // namespace
}  // namespace glassfuse::cli
