// Accuracy against the simulator's ground truth (default noise and missed detections, several seeds):
// goals, kicks (with their kicker), shots, passes, attack-start positions and offside decisions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kickscope/analyzer/events.h"
#include "kickscope/pipeline/import.h"
#include "kickscope/sim/match.h"
#include "support/sanitized.h"

namespace kickscope::analysis {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

TeamColor team_of(const Json& j, const char* key) {
  const std::string s = j.value(key, "");
  return s == "yellow" ? TeamColor::kYellow : s == "blue" ? TeamColor::kBlue : TeamColor::kUnknown;
}
Vec2 xy(const Json& j) {
  return Vec2(j.at(0).get<double>(), j.at(1).get<double>());
}

/// The log through the analysis exactly as `kickscope import` reads it (the pipeline's own function).
MatchResult analyze(const std::string& path) {
  pipeline::LogAnalysis a = pipeline::analyze_log(path, AnalysisConfig{});
  EXPECT_TRUE(a.result.ok()) << (a.result.ok() ? "" : a.result.error().message);
  EXPECT_TRUE(a.problems.empty()) << a.problems.front();
  return a.result.ok() ? std::move(a.result).value() : MatchResult{};
}

struct Figures {
  int goals_truth = 0, goals_found = 0, goals_matched = 0;
  int shots_truth = 0, shots_found = 0, shots_matched = 0;
  int passes_truth = 0, passes_found = 0, passes_matched = 0;
  int kicks_truth = 0, kicks_found = 0, kicks_matched = 0;  ///< every kick, kicker included (team and id)
  int offside_compared = 0, offside_agree = 0;
  int shot_attempts = 0;  ///< every kick with shot intent, also those aimed beyond the wide margin
  int wide_truth = 0, wide_found = 0, wide_matched = 0;  ///< shots with outcome wide; matched: wide on both sides
  int smothered = 0;                                     ///< shots and passes kicked into a robot at the kicker's front
  std::vector<double> attack_errors;
};

double f1(int matched, int truth, int found) {
  return truth + found == 0 ? 1.0 : 2.0 * matched / static_cast<double>(truth + found);
}

void compare(const MatchResult& r, const std::vector<Json>& truth, uint64_t seed, Figures& f) {
  // One kick is one event: no robot kicks twice within half a fit window (seed 41 once gave one kick three
  // times, each also a shot).
  for (size_t i = 1; i < r.kicks.size(); ++i) {
    const Kick& a = r.kicks[i - 1];
    const Kick& b = r.kicks[i];
    EXPECT_FALSE(a.team == b.team && a.robot_id == b.robot_id && b.t_s - a.t_s < 0.05)
        << "kick " << i << " repeats kick " << i - 1 << " at t " << a.t_s;
  }
  // Shots and passes as docs/analysis.md, "Ground truth", defines them: a shot is a kick with shot
  // intent whose true path crosses the goal line between the posts plus the margin ("aimed"), or beyond it up to
  // the wide margin past a post with no teammate receiving it first ("aimed_wide", outcome wide), or that scored;
  // kicks smothered by a robot at the kicker's front (no visible velocity change) are no kicks.
  std::vector<const Json*> t_goals, t_shots, t_passes, t_possessions;
  for (const auto& j : truth) {
    const std::string type = j.at("type");
    const bool smothered = j.value("smothered", false);
    if (type == "goal") t_goals.push_back(&j);
    if (type == "shot") ++f.shot_attempts;
    if (type == "shot" && !smothered &&
        (j.value("aimed", false) || j.value("aimed_wide", false) || j.value("outcome", "") == "goal")) {
      t_shots.push_back(&j);
    }
    if ((type == "shot" || type == "pass") && smothered) ++f.smothered;
    if (type == "pass" && !smothered) t_passes.push_back(&j);
    if (type == "possession") t_possessions.push_back(&j);
  }
  // Kicks: the same robot within 0.1 s; a kick smothered by a robot at the kicker's front (any intent) is none.
  std::vector<const Json*> t_kicks;
  for (const auto& j : truth) {
    if (j.at("type") == "kick" && !j.value("smothered", false)) t_kicks.push_back(&j);
  }
  std::vector<bool> kick_taken(t_kicks.size(), false);
  for (const Kick& kick : r.kicks) {
    bool matched = false;
    for (size_t i = 0; i < t_kicks.size() && !matched; ++i) {
      if (!kick_taken[i] && team_of(*t_kicks[i], "team") == kick.team &&
          kick.robot_id == t_kicks[i]->value("robot", 99u) &&
          std::abs(t_kicks[i]->at("t").get<double>() - kick.t_s) < 0.1) {
        kick_taken[i] = matched = true;
        ++f.kicks_matched;
      }
    }
    if (!matched) {
      std::printf("  extra kick (seed %llu): t %.3f %s/%u at (%.2f, %.2f) %.2f m/s\n",
                  static_cast<unsigned long long>(seed), kick.t_s, std::string(to_string(kick.team)).c_str(),
                  kick.robot_id.value_or(99), kick.pos_m.x(), kick.pos_m.y(), kick.speed_mps);
      for (const auto& e : truth) {
        if (std::abs(e.at("t").get<double>() - kick.t_s) < 0.3 && e.at("type") != "possession")
          std::printf("      near: %s\n", e.dump().substr(0, 230).c_str());
      }
    }
  }
  for (size_t i = 0; i < t_kicks.size(); ++i) {
    if (!kick_taken[i]) {
      std::printf("  missed kick (seed %llu): %s\n", static_cast<unsigned long long>(seed),
                  t_kicks[i]->dump().substr(0, 200).c_str());
    }
  }
  f.kicks_truth += static_cast<int>(t_kicks.size());
  f.kicks_found += static_cast<int>(r.kicks.size());
  // Goals: same team, within 2 s.
  std::vector<bool> used(t_goals.size(), false);
  for (const auto& g : r.goals) {
    if (g.revoked) continue;
    ++f.goals_found;
    for (size_t i = 0; i < t_goals.size(); ++i) {
      if (!used[i] && team_of(*t_goals[i], "by_team") == g.team &&
          std::abs(t_goals[i]->at("t").get<double>() - g.t_s) < 2.0) {
        used[i] = true;
        ++f.goals_matched;
        break;
      }
    }
  }
  f.goals_truth += static_cast<int>(t_goals.size());
  // Shots and passes: the kick time within 0.1 s and the same team.
  auto match_kicks = [&](const std::vector<const Json*>& t_events, const std::vector<size_t>& kicks, int& matched,
                         const char* what) {
    std::vector<bool> taken(t_events.size(), false);
    std::vector<int> pairs(kicks.size(), -1);
    for (size_t k = 0; k < kicks.size(); ++k) {
      const Kick& kick = r.kicks[kicks[k]];
      for (size_t i = 0; i < t_events.size(); ++i) {
        if (!taken[i] && team_of(*t_events[i], "team") == kick.team &&
            std::abs(t_events[i]->at("t").get<double>() - kick.t_s) < 0.1) {
          taken[i] = true;
          pairs[k] = static_cast<int>(i);
          ++matched;
          break;
        }
      }
    }
    // The differences, for diagnosis when a figure drops.
    for (size_t i = 0; i < t_events.size(); ++i) {
      if (!taken[i]) {
        std::printf("  missed %s: t %.3f %s %s\n", what, t_events[i]->at("t").get<double>(),
                    t_events[i]->value("team", "").c_str(), t_events[i]->dump().substr(0, 160).c_str());
      }
    }
    for (size_t k = 0; k < kicks.size(); ++k) {
      if (pairs[k] < 0) {
        const Kick& kick = r.kicks[kicks[k]];
        std::printf("  extra %s: t %.3f %s/%u at (%.2f, %.2f) %.2f m/s\n", what, kick.t_s,
                    std::string(to_string(kick.team)).c_str(), kick.robot_id.value_or(99), kick.pos_m.x(),
                    kick.pos_m.y(), kick.speed_mps);
      }
    }
    return pairs;
  };
  std::vector<size_t> shot_kicks, pass_kicks;
  for (const auto& s : r.shots) shot_kicks.push_back(s.kick);
  for (const auto& p : r.passes) pass_kicks.push_back(p.kick);
  f.shots_truth += static_cast<int>(t_shots.size());
  f.shots_found += static_cast<int>(shot_kicks.size());
  const auto shot_pairs = match_kicks(t_shots, shot_kicks, f.shots_matched, "shot");
  // Wide shots: the outcome wide on either side, and on both for a matched shot.
  for (const Json* t : t_shots) f.wide_truth += t->value("outcome", "") == "wide";
  for (size_t k = 0; k < r.shots.size(); ++k) {
    const bool wide = r.shots[k].outcome == ShotOutcome::kWide;
    f.wide_found += wide;
    if (shot_pairs[k] < 0) continue;
    const Json& t = *t_shots[static_cast<size_t>(shot_pairs[k])];
    const bool truth_wide = t.value("outcome", "") == "wide";
    f.wide_matched += wide && truth_wide;
    if (wide != truth_wide) {
      std::printf("  wide on one side: t %.3f analyzer %s, truth %s\n", r.shots[k].t_s,
                  std::string(to_string(r.shots[k].outcome)).c_str(), t.dump().substr(0, 200).c_str());
    }
  }
  f.passes_truth += static_cast<int>(t_passes.size());
  f.passes_found += static_cast<int>(pass_kicks.size());
  const auto pass_pairs = match_kicks(t_passes, pass_kicks, f.passes_matched, "pass");
  // Offside: completed passes both here and in the truth.
  for (size_t k = 0; k < r.passes.size(); ++k) {
    if (pass_pairs[k] < 0 || !r.passes[k].offside) continue;
    const Json& t = *t_passes[static_cast<size_t>(pass_pairs[k])];
    if (t.value("outcome", "") != "complete") continue;
    ++f.offside_compared;
    if (t.value("receiver_offside", false) == r.passes[k].offside->offside) ++f.offside_agree;
  }
  // Attack starts: the truth possession change of the same team nearest in time (within 1 s).
  for (const auto& a : r.attack_starts) {
    double best_dt = 1.0;
    const Json* best = nullptr;
    for (const Json* p : t_possessions) {
      const double dt = std::abs(p->at("t").get<double>() - a.t_s);
      if (team_of(*p, "team") == a.team && dt < best_dt) best_dt = dt, best = p;
    }
    if (best) f.attack_errors.push_back((xy(best->at("pos")) - a.pos_m).norm());
  }
}

TEST(sim_accuracy_test, against_ground_truth_on_several_seeds) {
  const fs::path dir = fs::path(KICKSCOPE_BINARY_DIR) / "tests" / "analyzer_sim";
  fs::create_directories(dir);
  Figures f;
  // Sixteen 5-minute matches: on four or five the F1 of shots and passes moves by 0.02-0.03 per event and
  // ranges over 0.92-0.98 from one set of matches to the next (docs/analysis.md); KICKSCOPE_SIM_SEEDS="1 2 3"
  // checks others.
  std::vector<uint64_t> seeds{11, 12, 13, 14, 21, 22, 23, 24, 31, 32, 33, 34, 41, 42, 43, 44};
  // Under the sanitizers a match takes about 5 times as long (10.9 s against 2 s), so one match runs: it goes
  // through every stage of simulation and analysis, which is what that pass checks for memory errors and
  // undefined behaviour; the F1 figures of one match vary too much for the thresholds below, which the normal
  // build checks on all sixteen. The match has a goal, so the goal checks still apply.
  if (kickscope::testing::kSanitized) seeds = {12};
  if (const char* env = std::getenv("KICKSCOPE_SIM_SEEDS")) {
    seeds.clear();
    std::istringstream in(env);
    for (uint64_t s = 0; in >> s;) seeds.push_back(s);
  }
  for (const uint64_t seed : seeds) {
    sim::SimConfig cfg;
    cfg.seed = seed;
    cfg.duration_s = 300.0;
    cfg.out_path = (dir / ("seed" + std::to_string(seed) + ".log.gz")).string();
    auto run = sim::run_match(cfg);
    ASSERT_TRUE(run.ok()) << run.error().message;
    std::vector<Json> truth;
    std::ifstream in(run->truth_path);
    for (std::string line; std::getline(in, line);) truth.push_back(Json::parse(line));
    compare(analyze(run->log_path), truth, seed, f);
  }
  std::sort(f.attack_errors.begin(), f.attack_errors.end());
  const double median = f.attack_errors.empty() ? 0.0 : f.attack_errors[f.attack_errors.size() / 2];
  const double goal_precision = f.goals_found ? f.goals_matched / static_cast<double>(f.goals_found) : 1.0;
  const double goal_recall = f.goals_truth ? f.goals_matched / static_cast<double>(f.goals_truth) : 1.0;
  const double offside_agreement = f.offside_compared ? f.offside_agree / static_cast<double>(f.offside_compared) : 1.0;
  std::printf(
      "goals truth %d found %d matched %d; shots truth %d (of %d attempts; %d shots/passes smothered) found %d "
      "matched %d (F1 %.3f; wide truth %d found %d matched %d, F1 %.3f); passes truth %d found %d matched %d (F1 "
      "%.3f); attack starts %zu, median error %.3f m; offside %d/%d agree (%.3f)\n",
      f.goals_truth, f.goals_found, f.goals_matched, f.shots_truth, f.shot_attempts, f.smothered, f.shots_found,
      f.shots_matched, f1(f.shots_matched, f.shots_truth, f.shots_found), f.wide_truth, f.wide_found, f.wide_matched,
      f1(f.wide_matched, f.wide_truth, f.wide_found), f.passes_truth, f.passes_found, f.passes_matched,
      f1(f.passes_matched, f.passes_truth, f.passes_found), f.attack_errors.size(), median, f.offside_agree,
      f.offside_compared, offside_agreement);
  std::printf("kicks truth %d found %d matched %d (F1 %.3f)\n", f.kicks_truth, f.kicks_found, f.kicks_matched,
              f1(f.kicks_matched, f.kicks_truth, f.kicks_found));
  EXPECT_GT(f.goals_truth, 0);
  EXPECT_EQ(goal_precision, 1.0);
  EXPECT_EQ(goal_recall, 1.0);
  if (kickscope::testing::kSanitized) return;
  // The accuracy target (docs/analysis.md, Ground truth): shots (wide ones included) and passes F1 >= 0.95.
  // Measured (docs/analysis.md, "Real data"): shots 1.000 on these seeds (0.980 and 0.939 on the two other sets
  // below, 0.978 on a fourth). Wide shots as an outcome: 0.909 (15 in the truth, so one shot moves it by about
  // 0.07); the bound says the analyzer finds them at all.
  EXPECT_GE(f1(f.shots_matched, f.shots_truth, f.shots_found), 0.95);
  EXPECT_GT(f.wide_truth, 0);
  EXPECT_GE(f1(f.wide_matched, f.wide_truth, f.wide_found), 0.7);
  // Passes: 0.985 on these seeds, 0.974 and 0.980 on two other sets of 16 (docs/analysis.md, "Real data"); the
  // goal is 0.97.
  EXPECT_GE(f1(f.passes_matched, f.passes_truth, f.passes_found), 0.97);
  // Kicks with the right kicker: 0.996 on these 16 seeds, 0.990 on 16 held-out ones, 0.990 on a third set
  // (docs/analysis.md, "Real data"; kicks deflected on at once within 60 degrees of their direction by a robot at
  // the ball count since the truth settles smothered kicks); the goal is 0.99.
  EXPECT_GE(f1(f.kicks_matched, f.kicks_truth, f.kicks_found), 0.99);
  EXPECT_LE(median, 0.15);
  EXPECT_GE(offside_agreement, 0.97);
}

}  // namespace
}  // namespace kickscope::analysis
