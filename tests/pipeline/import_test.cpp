// The import pipeline as a library: import_logs() stores what analyze_log() finds, logs in the order given
// (sequentially and in parallel), a log it cannot read is reported by name and leaves the others stored, and the
// velocity tracking stores the same whether a robot's series are held in memory or read from their file.
#include "kickscope/pipeline/import.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "kickscope/analyzer/match_db.h"
#include "kickscope/sim/match.h"
#include "support/temp_dir.h"

namespace kickscope::pipeline {
namespace {

/// A short simulated Division B match at `path` (3 v 3, 20 s of play).
void simulate(const std::string& path, uint64_t seed) {
  sim::SimConfig c;
  c.players_per_team = 3;
  c.seed = seed;
  c.duration_s = 20.0;
  c.half_time_break_s = 1.0;
  c.out_path = path;
  auto r = sim::run_match(c);
  ASSERT_TRUE(r.ok()) << r.error().message;
}

struct Counts {
  size_t kicks, passes, shots, goals, attack_starts;
  uint32_t yellow_score, blue_score;
  bool operator==(const Counts&) const = default;
};
Counts counts(const analysis::MatchResult& r) {
  return {r.kicks.size(),         r.passes.size(),     r.shots.size(),   r.goals.size(),
          r.attack_starts.size(), r.info.yellow_score, r.info.blue_score};
}

TEST(import_logs, stores_what_analyze_log_finds) {
  kickscope::testing::TempDir dir;
  const std::string log = dir.file("m.log");
  simulate(log, 41);
  const LogAnalysis analysed = analyze_log(log, analysis::AnalysisConfig{});
  ASSERT_TRUE(analysed.result.ok()) << analysed.result.error().message;
  EXPECT_TRUE(analysed.problems.empty());
  EXPECT_GT(analysed.result->kicks.size(), 0u);
  EXPECT_GT(analysed.result->tracked.size(), 1000u);  // no database: the samples stay in the result

  auto db = analysis::MatchDatabase::open(dir.file("m.db"));
  ASSERT_TRUE(db.ok()) << db.error().message;
  std::vector<Counts> stored;
  ImportProgress progress;
  progress.stored = [&](const ImportedLog& l, const analysis::MatchResult& r) {
    EXPECT_EQ(l.path, log);
    stored.push_back(counts(r));
  };
  progress.problem = [](const std::string& m) { ADD_FAILURE() << m; };
  const std::vector<ImportSource> paths{{log, std::nullopt}};
  auto logs = import_logs(*db, paths, ImportOptions{}, progress);
  ASSERT_TRUE(logs.ok()) << logs.error().message;
  ASSERT_EQ(logs->size(), 1u);
  EXPECT_EQ((*logs)[0].outcome, LogOutcome::kStored);
  EXPECT_EQ((*logs)[0].match_id, 1);
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_EQ(stored[0], counts(*analysed.result));
}

TEST(import_logs, reports_an_unreadable_log_by_name_and_stores_the_others_in_order) {
  kickscope::testing::TempDir dir;
  const std::string a = dir.file("a.log"), b = dir.file("b.log"), missing = dir.file("missing.log");
  simulate(a, 42);
  simulate(b, 43);
  const std::vector<ImportSource> paths{{a, std::nullopt}, {missing, std::nullopt}, {b, std::nullopt}};
  for (int jobs : {1, 2, 3}) {
    SCOPED_TRACE("jobs " + std::to_string(jobs));
    auto db = analysis::MatchDatabase::open(dir.file("j" + std::to_string(jobs) + ".db"));
    ASSERT_TRUE(db.ok()) << db.error().message;
    std::vector<std::string> said;
    ImportProgress progress;
    progress.problem = [&](const std::string& m) { said.push_back("problem " + m); };
    progress.stored = [&](const ImportedLog& l, const analysis::MatchResult&) { said.push_back("stored " + l.path); };
    ImportOptions options;
    options.jobs = jobs;
    auto logs = import_logs(*db, paths, options, progress);
    ASSERT_TRUE(logs.ok()) << logs.error().message;
    ASSERT_EQ(logs->size(), 3u);
    EXPECT_EQ((*logs)[0].outcome, LogOutcome::kStored);
    EXPECT_EQ((*logs)[0].match_id, 1);
    EXPECT_EQ((*logs)[1].outcome, LogOutcome::kUnreadable);
    EXPECT_EQ((*logs)[1].match_id, 0);
    EXPECT_EQ((*logs)[2].outcome, LogOutcome::kStored);
    EXPECT_EQ((*logs)[2].match_id, 2);
    ASSERT_EQ(said.size(), 3u);
    EXPECT_EQ(said[0], "stored " + a);
    EXPECT_EQ(said[1].rfind("problem " + missing + ": ", 0), 0u) << said[1];
    EXPECT_EQ(said[2], "stored " + b);
  }
}

/// Every row of `table`, each value as text (a real bit for bit, as its bytes in hex); NULL as "NULL".
std::vector<std::string> rows_of(analysis::MatchDatabase& db, const std::string& table) {
  std::vector<std::string> out;
  auto q = db.prepare("SELECT * FROM " + table);
  EXPECT_TRUE(q.ok()) << q.error().message;
  if (!q.ok()) return out;
  while (q->next()) {
    std::string row;
    for (int c = 0; c < q->column_count(); ++c) {
      if (q->is_null(c)) {
        row += "NULL";
      } else if (q->type(c) == analysis::ColumnType::kReal) {
        const double v = q->real(c);
        uint64_t bits = 0;
        std::memcpy(&bits, &v, sizeof v);
        row += std::to_string(bits);
      } else {
        row += q->text(c);
      }
      row += "|";
    }
    out.push_back(row);
  }
  return out;
}

TEST(import_logs, velocity_tracking_is_the_same_from_memory_and_from_the_file) {
  kickscope::testing::TempDir dir;
  const std::string log = dir.file("m.log");
  simulate(log, 44);
  std::vector<std::vector<std::string>> tables;
  for (size_t held : {size_t{0}, size_t{1} << 20}) {
    auto db = analysis::MatchDatabase::open(dir.file("m" + std::to_string(held) + ".db"));
    ASSERT_TRUE(db.ok()) << db.error().message;
    ImportOptions options;
    options.velocity_rows_held = held;
    const std::vector<ImportSource> paths{{log, std::nullopt}};
    auto logs = import_logs(*db, paths, options, ImportProgress{});
    ASSERT_TRUE(logs.ok()) << logs.error().message;
    for (const char* table : {"velocity_tracking", "velocity_segments", "velocity_samples"}) {
      tables.push_back(rows_of(*db, table));
    }
  }
  ASSERT_EQ(tables.size(), 6u);
  EXPECT_GT(tables[0].size(), 30u);    // 6 robots, 2 comparisons, 3 axes
  EXPECT_GT(tables[2].size(), 1000u);  // 6 robots, 20 s every 50 ms
  for (size_t t = 0; t < 3; ++t) EXPECT_EQ(tables[t], tables[t + 3]) << t;
}

TEST(stored_match_line, gives_the_score_and_the_event_counts) {
  analysis::MatchResult r;
  r.info.yellow_name = "Yellow FC";
  r.info.blue_name = "Blue United";
  r.info.yellow_score = 2;
  r.info.blue_score = 1;
  r.kicks.resize(7);
  r.passes.resize(4);
  r.shots.resize(3);
  r.goals.resize(3);
  r.attack_starts.resize(5);
  EXPECT_EQ(stored_match_line(ImportedLog{"logs/m.log", LogOutcome::kStored, 12}, r),
            "logs/m.log: match 12: Yellow FC 2:1 Blue United, 7 kicks, 4 passes, 3 shots, 3 goals, 5 attack starts");
}

}  // namespace
}  // namespace kickscope::pipeline
