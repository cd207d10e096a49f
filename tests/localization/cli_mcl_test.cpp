// `kickscope mcl`: the figures it prints and its usage errors (runs the real executable).
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run.h"

namespace kickscope {
namespace {

TEST(cli_mcl_test, json_figures_for_robocup_junior) {
  const auto r = testing::run_kickscope("mcl --field rcj --seed 2 --duration 6 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("field"), "rcj");
  EXPECT_EQ(j.at("scans"), 120);
  ASSERT_TRUE(j.at("convergence_time_s").is_number());
  EXPECT_LT(j.at("convergence_time_s").get<double>(), 6.0);
  EXPECT_LT(j.at("mad_x_m").get<double>(), 0.02);
  EXPECT_LT(j.at("mad_y_m").get<double>(), 0.02);
}

TEST(cli_mcl_test, text_output_names_the_figures) {
  const auto r = testing::run_kickscope("mcl --field ssl-div-b --duration 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("field ssl-div-b, seed 1, 3.0 s, 400 particles, 60 scans; start 0.50 m and 30 deg off"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("mean absolute deviation over the whole run: x "), std::string::npos) << r.out;
  // The older spelling runs the same experiment and prints the canonical name.
  const auto old = testing::run_kickscope("mcl --field divb --duration 3");
  ASSERT_EQ(old.exit_code, 0) << old.err;
  EXPECT_EQ(old.out, r.out);
}

TEST(cli_mcl_test, usage_errors) {
  auto r = testing::run_kickscope("mcl --field moon");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "kickscope mcl: --field: expected ssl-div-a, ssl-div-b or rcj, got 'moon'\n");
  r = testing::run_kickscope("mcl --duration 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "kickscope mcl: --duration: expected 0 < T <= 600\n");
  r = testing::run_kickscope("mcl --particles 3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "kickscope mcl: --particles: expected 10 to 100000\n");
}

}  // namespace
}  // namespace kickscope
