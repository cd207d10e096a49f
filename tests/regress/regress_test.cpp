// Controller regression runs: stored runs pass on unchanged code, a detuned gain fails naming the metric,
// corrupt or missing run files are errors, baselines change only with --update.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "kickscope/evaluation/regress_run.h"
#include "kickscope/sim/regress.h"
#include "support/temp_dir.h"

namespace kickscope::sim {
namespace {

using evaluation::evaluate_run;
using evaluation::measure_run;
using evaluation::regress_run;

namespace fs = std::filesystem;

const std::string kRuns = std::string(KICKSCOPE_DATA_DIR) + "/runs";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

std::vector<std::string> worse(const RunResult& run) {
  std::vector<std::string> names;
  for (const MetricResult& m : run.metrics) {
    if (m.verdict == Verdict::kWorse) names.push_back(m.name);
  }
  return names;
}

// The same check as CI's `kickscope regress data/runs/*.json`, through the library.
TEST(Regress, StoredRunsPassOnUnchangedCode) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(kRuns)) {
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  }
  ASSERT_GE(files.size(), 6u);
  for (const std::string& f : files) {
    const RunResult run = regress_run(f, false);
    EXPECT_EQ(run.error, "") << f;
    EXPECT_FALSE(run.regressed()) << format_table({run});
    EXPECT_FALSE(run.metrics.empty()) << f;
  }
}

TEST(Regress, DetunedIntegralGainFailsNamingTheMetric) {
  auto manifest = load_manifest(kRuns + "/trapezoid_x.json");
  ASSERT_TRUE(manifest) << manifest.error().message;
  EXPECT_FALSE(evaluate_run(*manifest).regressed());
  manifest->controller.pid_xy.gains.ki /= 10.0f;  // 5 /s -> 0.5 /s: the robot lags the trapezoid
  const RunResult run = evaluate_run(*manifest);
  ASSERT_EQ(run.error, "");
  EXPECT_TRUE(run.regressed());
  EXPECT_EQ(worse(run), std::vector<std::string>{"vel_rmse_forward_mps"});
  const std::string table = format_table({run});
  EXPECT_NE(table.find("vel_rmse_forward_mps"), std::string::npos);
  EXPECT_NE(table.find("WORSE"), std::string::npos);
  const std::string xml = junit_xml({run});
  EXPECT_NE(xml.find("failures=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure message=\"vel_rmse_forward_mps got worse"), std::string::npos) << xml;
}

TEST(Regress, DetunedFeedForwardFailsOnTheSideways) {
  auto manifest = load_manifest(kRuns + "/trapezoid_y.json");
  ASSERT_TRUE(manifest) << manifest.error().message;
  manifest->controller.feedforward_gain = 0.8f;
  const RunResult run = evaluate_run(*manifest);
  ASSERT_EQ(run.error, "");
  const std::vector<std::string> names = worse(run);
  EXPECT_NE(std::find(names.begin(), names.end(), "vel_rmse_left_mps"), names.end()) << format_table({run});
  EXPECT_NE(std::find(names.begin(), names.end(), "latency_left_s"), names.end()) << format_table({run});
}

TEST(Regress, SlowRobotMissesTheBall) {
  auto manifest = load_manifest(kRuns + "/intercept.json");
  ASSERT_TRUE(manifest) << manifest.error().message;
  manifest->controller.max_wheel_speed_radps = 20.0f;  // about 0.5 m/s top speed
  const RunResult run = evaluate_run(*manifest);
  ASSERT_EQ(run.error, "");
  const std::vector<std::string> names = worse(run);
  EXPECT_NE(std::find(names.begin(), names.end(), "ball_reached"), names.end()) << format_table({run});
  EXPECT_NE(std::find(names.begin(), names.end(), "time_to_ball_s"), names.end()) << format_table({run});
}

TEST(Regress, SlowTurningMakesThePassingSequenceSlower) {
  auto manifest = load_manifest(kRuns + "/passing.json");
  ASSERT_TRUE(manifest) << manifest.error().message;
  EXPECT_EQ(measure_run(*manifest).at("passes_completed"), 3.0);
  manifest->controller.max_omega_radps = 2.0f;  // from 10 rad/s
  const RunResult run = evaluate_run(*manifest);
  ASSERT_EQ(run.error, "");
  EXPECT_EQ(worse(run), std::vector<std::string>{"sequence_time_s"}) << format_table({run});
}

TEST(Regress, MissingRunFileIsAnError) {
  const RunResult run = regress_run("/nonexistent/run.json", false);
  EXPECT_EQ(run.error, "/nonexistent/run.json: no such run file");
  EXPECT_FALSE(run.regressed());
  const std::string xml = junit_xml({run});
  EXPECT_NE(xml.find("errors=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<error message=\"/nonexistent/run.json: no such run file\"/>"), std::string::npos) << xml;
}

TEST(Regress, TruncatedRunFileIsAnErrorWithTheOffset) {
  kickscope::testing::TempDir dir;
  const std::string path = dir.file("truncated.json");
  const std::string text = slurp(kRuns + "/trapezoid_x.json");
  spit(path, text.substr(0, 40));
  const RunResult run = regress_run(path, false);
  EXPECT_EQ(run.error.rfind(path + ":40: not a JSON run file (parse error at line", 0), 0u) << run.error;
  EXPECT_TRUE(run.metrics.empty());
}

TEST(Regress, ContentErrorsNameTheKey) {
  const std::string text = slurp(kRuns + "/trapezoid_x.json");
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    auto m = parse_manifest(t, "run.json");
    return m ? std::string("parsed") : m.error().message;
  };
  EXPECT_EQ(with("\"kp\": 0.5", "\"kpp\": 0.5"), "run.json: controller.pid_xy.kpp: unknown key");
  EXPECT_EQ(with("\"kp\": 0.5", "\"kp\": \"high\""), "run.json: controller.pid_xy.kp: expected a number");
  EXPECT_EQ(with("\"kind\": \"commands\"", "\"kind\": \"dance\""),
            "run.json: scenario.kind: expected commands, heading_step, goto, intercept, pass or ball_follow");
  EXPECT_EQ(with("\"format\": \"kickscope-run/1\"", "\"format\": \"kickscope-run/2\""),
            "run.json: format: expected \"kickscope-run/1\"");
  EXPECT_EQ(with("\"better\": \"lower\"", "\"better\": \"smaller\""),
            "run.json: metrics[0].better: expected lower or higher");
  EXPECT_EQ(with("\"abs_tol\": 0.005,", ""), "parsed");
  EXPECT_EQ(with("\"duration_s\": 4.5", "\"duration_s\": -1"), "run.json: scenario.duration_s: must be > 0");
  EXPECT_EQ(parse_manifest("[]", "run.json").error().message, "run.json: expected an object");
}

TEST(Regress, UnknownMetricIsAnErrorNotAPass) {
  std::string text = slurp(kRuns + "/trapezoid_x.json");
  const std::string from = "\"name\": \"vel_rmse_forward_mps\"";
  text.replace(text.find(from), from.size(), "\"name\": \"vel_rmse_fwd\"");
  kickscope::testing::TempDir dir;
  const std::string path = dir.file("unknown_metric.json");
  spit(path, text);
  const RunResult run = regress_run(path, false);
  EXPECT_EQ(run.error, path + ": metrics.vel_rmse_fwd: not produced by this scenario");
}

TEST(Regress, BaselineChangesOnlyWithUpdate) {
  std::string text = slurp(kRuns + "/trapezoid_x.json");
  const std::string from = "\"name\": \"latency_forward_s\",\n      \"baseline\": ";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  const auto end = text.find(',', at + from.size());
  text.replace(at + from.size(), end - at - from.size(), "0.01");  // pretend it used to be 10 ms
  kickscope::testing::TempDir dir;
  const std::string path = dir.file("update.json");
  spit(path, text);

  const RunResult before = regress_run(path, false);
  EXPECT_EQ(worse(before), std::vector<std::string>{"latency_forward_s"});
  EXPECT_EQ(slurp(path), text);  // a failing run never rewrites the file

  const RunResult updated = regress_run(path, true);
  EXPECT_TRUE(updated.updated);
  EXPECT_EQ(worse(updated), std::vector<std::string>{"latency_forward_s"});  // compared with the old baseline
  EXPECT_NE(slurp(path), text);
  const RunResult after = regress_run(path, false);
  EXPECT_EQ(after.error, "");
  EXPECT_FALSE(after.regressed()) << format_table({after});
  // Everything but the baselines is kept: the file still parses to the same scenario and controller.
  auto reread = load_manifest(path);
  ASSERT_TRUE(reread) << reread.error().message;
  EXPECT_EQ(reread->controller.pid_xy.gains.ki, 5.0f);
  EXPECT_EQ(reread->scenario.commands.size(), 5u);
}

TEST(Regress, ToleranceDirectionAndNotReached) {
  Manifest m;
  m.path = "hand.json";
  m.metrics = {{"lower_abs", 1.0, 0.1, 0.0, Better::kLower},     {"lower_rel", 2.0, 0.0, 0.1, Better::kLower},
               {"higher", 1.0, 0.5, 0.0, Better::kHigher},       {"improved", 1.0, 0.1, 0.0, Better::kLower},
               {"lost", 0.5, 0.1, 0.0, Better::kLower},          {"found", std::nan(""), 0.1, 0.0, Better::kLower},
               {"never", std::nan(""), 0.1, 0.0, Better::kLower}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto r = compare_metrics(m, {{"lower_abs", 1.11},
                               {"lower_rel", 2.19},
                               {"higher", 0.4},
                               {"improved", 0.8},
                               {"lost", nan},
                               {"found", 0.3},
                               {"never", nan}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->size(), 7u);
  EXPECT_EQ((*r)[0].verdict, Verdict::kWorse);  // 0.11 > 0.1
  EXPECT_EQ((*r)[1].verdict, Verdict::kOk);     // 0.19 < 10 % of 2
  EXPECT_NEAR((*r)[1].allowed, 0.2, 1e-12);
  EXPECT_EQ((*r)[2].verdict, Verdict::kWorse);  // higher is better, dropped by 0.6
  EXPECT_EQ((*r)[3].verdict, Verdict::kBetter);
  EXPECT_EQ((*r)[4].verdict, Verdict::kWorse);  // reached before, not any more
  EXPECT_EQ((*r)[5].verdict, Verdict::kBetter);
  EXPECT_EQ((*r)[6].verdict, Verdict::kOk);
}

TEST(Regress, RunsAreDeterministic) {
  auto manifest = load_manifest(kRuns + "/goto_obstacles.json");
  ASSERT_TRUE(manifest) << manifest.error().message;
  const auto a = measure_run(*manifest), b = measure_run(*manifest);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, value] : a) {
    if (std::isnan(value)) {
      EXPECT_TRUE(std::isnan(b.at(name))) << name;
    } else {
      EXPECT_EQ(value, b.at(name)) << name;
    }
  }
}

TEST(Regress, GoToKeepsClearOfTheObstacles) {
  auto manifest = load_manifest(kRuns + "/goto_obstacles.json");
  ASSERT_TRUE(manifest) << manifest.error().message;
  const ScenarioTrace trace = run_scenario(manifest->scenario, manifest->controller);
  // The straight line passes 0.05 m from the first obstacle; the detour keeps at least 0.2 m (centre to centre).
  EXPECT_GT(trace.metrics.at("min_clearance_m"), 0.2);
  EXPECT_LT(trace.metrics.at("final_error_m"), 0.05);
  EXPECT_FALSE(std::isnan(trace.metrics.at("time_to_target_s")));
}

}  // namespace
}  // namespace kickscope::sim

namespace kickscope::sim {
namespace {

using evaluation::evaluate_run;
using evaluation::regress_run;

const std::string kRealDir = std::string(KICKSCOPE_SHARED_DIR) + "/data/real/robocin-div-a/robocin-vs-tigers";
const std::string kRealRun = std::string(KICKSCOPE_DATA_DIR) + "/runs/real/robocin_w0_r3.json";

TEST(RegressReal, RecordedCommandsReplayAgainstTheRecordedMotion) {
  if (!std::filesystem::exists(kRealDir)) GTEST_SKIP() << "real data not found: " << kRealDir;
  auto manifest = load_manifest(kRealRun);
  ASSERT_TRUE(manifest) << manifest.error().message;
  const ScenarioSpec& s = manifest->scenario;
  EXPECT_TRUE(s.hold);
  EXPECT_GT(s.commands.size(), 200u);  // about 100 Hz over 2.76 s
  EXPECT_GT(s.recorded_poses.size(), 200u);
  EXPECT_NEAR(s.duration_s, 2.76, 1e-9);
  // Start pose: RobôCIn robot 3's first tracked pose in the window (mm in the file).
  EXPECT_NEAR(s.start_pos_m.x(), 0.916236, 1e-6);
  EXPECT_NEAR(s.start_pos_m.y(), 0.197611, 1e-6);
  const RunResult run = evaluate_run(*manifest);
  EXPECT_EQ(run.error, "");
  EXPECT_FALSE(run.regressed()) << format_table({run});
}

TEST(RegressReal, MissingRecordedDataIsAnError) {
  if (!std::filesystem::exists(kRealDir)) GTEST_SKIP() << "real data not found: " << kRealDir;
  // The recorded-data paths are relative to the run file: a copy elsewhere no longer finds them.
  kickscope::testing::TempDir dir;
  const std::string path = dir.file("moved_real.json");
  spit(path, slurp(kRealRun));
  const RunResult run = regress_run(path, false);
  const std::string csv = (fs::path(path).parent_path() /
                           "../../../../shared/data/real/robocin-div-a/robocin-vs-tigers/kickEvent0_commands.csv")
                              .lexically_normal()
                              .string();
  EXPECT_EQ(run.error, path + ": scenario.recorded: " + csv + ": cannot read recorded data");
}

}  // namespace
}  // namespace kickscope::sim
