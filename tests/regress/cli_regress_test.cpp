// `kickscope regress` through the executable: exit codes, the table, JUnit XML and --update. Skips until the
// command is listed in `kickscope --help` (the lead wires cmd_regress into cli/main.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/run.h"
#include "support/temp_dir.h"

namespace {

using kickscope::testing::run_kickscope;
using kickscope::testing::TempDir;

const std::string kRuns = std::string(KICKSCOPE_DATA_DIR) + "/runs";

bool regress_wired() {
  return run_kickscope("--help").out.find("regress") != std::string::npos;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CliRegress, StoredRunsPassAndWriteJUnit) {
  if (!regress_wired()) GTEST_SKIP() << "kickscope regress is not in cli/main.cpp yet";
  TempDir dir;
  const auto r = run_kickscope("regress '" + kRuns + "' --junit '" + dir.file("junit.xml") + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("trapezoid_x"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("WORSE"), std::string::npos) << r.out;
  const std::string xml = slurp(dir.file("junit.xml"));
  EXPECT_NE(xml.find("<testsuites name=\"kickscope regress\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("failures=\"0\" errors=\"0\""), std::string::npos) << xml;
}

TEST(CliRegress, DetunedGainExitsOneNamingTheMetric) {
  if (!regress_wired()) GTEST_SKIP() << "kickscope regress is not in cli/main.cpp yet";
  TempDir dir;
  std::string text = slurp(kRuns + "/trapezoid_x.json");
  const std::string from = "\"ki\": 5.0";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "\"ki\": 0.5");
  const std::string path = dir.file("detuned.json");
  std::ofstream(path) << text;
  const auto r = run_kickscope("regress '" + path + "'");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("vel_rmse_forward_mps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("WORSE"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(path), text);  // never rewritten without --update
  const auto u = run_kickscope("regress --update '" + path + "'");
  EXPECT_EQ(u.exit_code, 0) << u.out << u.err;
  EXPECT_EQ(run_kickscope("regress '" + path + "'").exit_code, 0);
}

TEST(CliRegress, MissingOrCorruptRunIsNeverAPass) {
  if (!regress_wired()) GTEST_SKIP() << "kickscope regress is not in cli/main.cpp yet";
  TempDir dir;
  const std::string corrupt = dir.file("corrupt.json");
  std::ofstream(corrupt) << "{\"format\": ";
  const auto r = run_kickscope("regress '" + corrupt + "' '" + kRuns + "/trapezoid_x.json'");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find(corrupt + ":11: not a JSON run file"), std::string::npos) << r.err;
  const auto m = run_kickscope("regress '" + dir.file("absent.json") + "'");
  EXPECT_EQ(m.exit_code, 3);
  EXPECT_EQ(m.err, dir.file("absent.json") + ": no such run file\n");
  EXPECT_EQ(run_kickscope("regress").exit_code, 2);
  EXPECT_EQ(run_kickscope("regress --bogus").exit_code, 2);
  EXPECT_EQ(run_kickscope("regress '" + dir.path().string() + "/absent_folder'").exit_code, 3);
}

}  // namespace
