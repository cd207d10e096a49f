// The `kickscope sim` command: summary, exit codes and error texts.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "sim/sim_test_util.h"

namespace kickscope::sim {
namespace {

#ifdef KICKSCOPE_EXE
struct CliRun {
  int code = -1;
  std::string out;
  std::string err;
};

CliRun run_cli(const std::filesystem::path& dir, const std::string& args) {
  const std::string out = (dir / "stdout.txt").string();
  const std::string err = (dir / "stderr.txt").string();
  const std::string cmd = std::string(KICKSCOPE_EXE) + " sim " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = testing::read_all(out);
  r.err = testing::read_all(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

TEST(sim_cli, writes_log_and_truth_and_prints_a_summary) {
  const auto dir = testing::scratch_dir();
  const CliRun r = run_cli(dir, "--duration 20 --seed 5 --out " + (dir / "m.log.gz").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("Simulated 20 s of play (Division B, 6 v 6, seed 5): KS Yellow ", 0), 0u) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "m.log.gz"));
  EXPECT_TRUE(std::filesystem::exists(dir / "m.truth.jsonl"));
}

TEST(sim_cli, configuration_errors_exit_2_and_write_nothing) {
  const auto dir = testing::scratch_dir();
  const std::string out = " --out " + (dir / "m.log").string();
  CliRun r = run_cli(dir, "--division C" + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "kickscope sim: division: must be A or B, got 'C'\n");
  r = run_cli(dir, "--players 12" + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "kickscope sim: players: must be between 1 and 11, got 12\n");
  r = run_cli(dir, "--duration -3" + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "kickscope sim: duration: must be a positive number of seconds, got -3\n");
  r = run_cli(dir, "--duration 5");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "kickscope sim: out: an output file is required\n");
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(sim_cli, field_takes_the_canonical_names_and_the_old_spellings) {
  const auto dir = testing::scratch_dir();
  const std::string args = " --players 2 --duration 5 --seed 4 --out ";
  const CliRun canonical = run_cli(dir, "--field ssl-div-a" + args + (dir / "a.log").string());
  EXPECT_EQ(canonical.code, 0) << canonical.err;
  EXPECT_EQ(canonical.out.rfind("Simulated 5 s of play (Division A, 2 v 2, seed 4): ", 0), 0u) << canonical.out;
  const CliRun old = run_cli(dir, "--division A" + args + (dir / "b.log").string());
  EXPECT_EQ(old.code, 0) << old.err;
  EXPECT_EQ(testing::read_all((dir / "a.log").string()), testing::read_all((dir / "b.log").string()));
  const std::string out = " --out " + (dir / "c.log").string();
  CliRun r = run_cli(dir, "--field ssl-div-b --division A" + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "kickscope sim: --field ssl-div-b and --division A name different divisions\n");
  r = run_cli(dir, "--field div-c" + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "kickscope sim: --field: expected ssl-div-a, ssl-div-b or rcj, got 'div-c'\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "c.log"));
}

TEST(sim_cli, unwritable_output_exits_4) {
  const auto dir = testing::scratch_dir();
  const CliRun r = run_cli(dir, "--duration 5 --out " + (dir / "no/such/dir/m.log").string());
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("no/such/dir/m.log"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}
#else
TEST(sim_cli, needs_the_kickscope_binary) {
  GTEST_SKIP() << "the kickscope target is not part of this build";
}
#endif

}  // namespace
}  // namespace kickscope::sim
