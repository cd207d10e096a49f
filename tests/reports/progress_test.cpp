// The progress bar: its text, and silence when the stream is not a terminal.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "kickscope/reports/progress.h"

namespace kickscope::reports {
namespace {

std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
  return s;
}

TEST(progress_test, render) {
  EXPECT_EQ(ProgressBar::render("report", 5, 10, 10), "\rreport [#####-----]  50% (5/10)");
  EXPECT_EQ(ProgressBar::render("import", 3, 3, 4), "\rimport [####] 100% (3/3)");
  EXPECT_EQ(ProgressBar::render("x", 0, 0, 2), "\rx [##] 100% (0/0)");
}

TEST(progress_test, silent_when_not_a_terminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressBar bar("report", f);  // a regular file is not a terminal
    EXPECT_FALSE(bar.enabled());
    bar.update(1, 2);
    bar.update(2, 2);
  }
  EXPECT_EQ(contents(f), "");
  std::fclose(f);
}

TEST(progress_test, draws_when_enabled_and_ends_the_line) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressBar bar("r", f, true);
    bar.update(1, 4);
    bar.update(1, 4);  // unchanged: not redrawn
    bar.update(4, 4);
  }
  const std::string a = ProgressBar::render("r", 1, 4, 30), b = ProgressBar::render("r", 4, 4, 30);
  EXPECT_EQ(contents(f), a + b + "\n");
  std::fclose(f);
}

}  // namespace
}  // namespace kickscope::reports
