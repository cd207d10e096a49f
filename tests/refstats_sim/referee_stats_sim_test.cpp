// Referee statistics on a simulated log against the simulator's ground truth: every referee command the
// simulated game controller issued is one phase, at the same time, and the time per command group and the goals
// equal the figures computed by hand from the truth file.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "kickscope/analyzer/referee_stats.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "kickscope/sim/match.h"
#include "support/temp_dir.h"

namespace kickscope::analysis {
namespace {

TEST(referee_stats_sim_test, phases_and_times_match_the_ground_truth) {
  kickscope::testing::TempDir dir;
  sim::SimConfig c;
  c.division = 'B';
  c.players_per_team = 4;
  c.seed = 21;
  c.duration_s = 120.0;
  c.out_path = dir.file("m.log");
  auto sim = sim::run_match(c);
  ASSERT_TRUE(sim) << sim.error().message;

  RefereeStatsBuilder builder;
  auto reader = ssl_log::LogReader::open(c.out_path);
  ASSERT_TRUE(reader);
  ssl_log::MessageDecoder decoder;
  RefereeMessage ref;
  ssl_log::Record rec;
  while (reader->next(rec)) {
    if (rec.type != ssl_log::kRefbox2013) continue;
    ASSERT_TRUE(decoder.decode_referee(rec.payload, ref));
    builder.add(ref);
  }
  const RefereeStats s = builder.finish();

  // The truth's referee commands, by hand: each lasts until the next; the last until the end of the log.
  struct Cmd {
    double t;
    std::string command;
    std::string stage;
  };
  std::vector<Cmd> truth;
  int truth_goals_yellow = 0, truth_goals_blue = 0;
  std::ifstream in(sim->truth_path);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j["type"] == "referee_command") {
      truth.push_back({j["t"].get<double>(), j["command"].get<std::string>(), j["stage"].get<std::string>()});
    }
    if (j["type"] == "goal") (j["by_team"] == "yellow" ? truth_goals_yellow : truth_goals_blue) += 1;
  }
  ASSERT_GT(truth.size(), 5u) << "a 2-minute match has kick-offs, stoppages and restarts";

  // Stage changes without a new command also start a phase; the command phases are those starting at a command.
  std::vector<const GamePhase*> command_phases;
  size_t next = 0;
  for (const auto& p : s.phases) {
    if (next < truth.size() && std::abs(p.start_t_s - truth[next].t) < 1e-3) {
      command_phases.push_back(&p);
      ++next;
    }
  }
  ASSERT_EQ(command_phases.size(), truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    EXPECT_EQ(std::string(to_string(command_phases[i]->command)), truth[i].command) << "phase " << i;
    EXPECT_NEAR(command_phases[i]->start_t_s, truth[i].t, 1e-3) << "phase " << i;
  }
  std::map<CommandGroup, double> by_hand;
  const double end_t = *s.end_t_s;
  for (size_t i = 0; i < truth.size(); ++i) {
    const double until = i + 1 < truth.size() ? truth[i + 1].t : end_t;
    Command cmd = Command::kHalt;
    for (int v = 0; v <= 17; ++v) {
      if (to_string(static_cast<Command>(v)) == truth[i].command) cmd = static_cast<Command>(v);
    }
    by_hand[command_group(cmd, false)] += until - truth[i].t;
  }
  for (const auto& [group, seconds] : by_hand) {
    EXPECT_NEAR(
        s.time_total_s[static_cast<size_t>(group)] +
            (group == CommandGroup::kHalt ? s.time_total_s[static_cast<size_t>(CommandGroup::kHaltSubstitution)] : 0.0),
        seconds, 0.01)
        << to_string(group);
  }
  EXPECT_EQ(s.yellow.goals, static_cast<uint32_t>(truth_goals_yellow));
  EXPECT_EQ(s.blue.goals, static_cast<uint32_t>(truth_goals_blue));
  EXPECT_EQ(s.yellow.goals, sim->yellow_score);
  EXPECT_EQ(s.blue.goals, sim->blue_score);
  EXPECT_FALSE(s.starts_mid_match);
  EXPECT_GE(by_hand.size(), 4u) << "running, stop, halt and kick-off at least";
}

}  // namespace
}  // namespace kickscope::analysis
