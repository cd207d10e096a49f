// `kickscope import LOG... --db FILE [--config FILE] [-j N]`: decode, analyse and store matches in the database.
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <future>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>

#include "commands.h"
#include "kickscope/analyzer/match_analyzer.h"
#include "kickscope/analyzer/match_db.h"
#include "kickscope/analyzer/referee_stats_db.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "options.h"
#include "velocity_import.h"

namespace kickscope::cli {

/// Reads one log and feeds its vision, referee and tracker records to a MatchAnalyzer, in log order.
/// Undecodable records are skipped and reported in `problems` ("path:offset: message"); a log that cannot
/// be opened is an error.
/// With a `writer`, tracked samples stream into it as they are taken (memory independent of the log length).
/// With `extras`, the same pass also feeds the referee statistics and the velocity tracking.
Result<analysis::MatchResult> analyze_log(const std::string& path, const analysis::AnalysisConfig& config,
                                          std::vector<std::string>& problems, analysis::MatchWriter* writer,
                                          LogExtras* extras) {
  auto reader = ssl_log::LogReader::open(path);
  if (!reader) return reader.error();
  ssl_log::MessageDecoder decoder;
  analysis::MatchAnalyzer analyzer(config);
  std::optional<Error> sink_error;
  if (writer != nullptr) {
    analyzer.set_tracked_sink([&](const analysis::TrackedSample& s) {
      if (sink_error) return;
      if (Status st = writer->add_tracked(s); !st) sink_error = st.error();
    });
  }
  ssl_log::Record rec;
  VisionPacket vision;
  RefereeMessage referee;
  TrackedFrame tracked;
  std::vector<RobotTelemetry> telemetry;
  while (reader->next(rec)) {
    Status st = Ok{};
    switch (rec.type) {
      case ssl_log::kVision2010:
      case ssl_log::kVision2014:
        st = decoder.decode_vision(rec.payload, rec.type == ssl_log::kVision2010, vision);
        if (!st) break;
        if (vision.geometry) analyzer.add_geometry(*vision.geometry);
        if (vision.detection) analyzer.add_detection(*vision.detection);
        if (vision.detection && extras != nullptr) extras->velocity.add_detection(*vision.detection);
        break;
      case ssl_log::kRefbox2013:
        st = decoder.decode_referee(rec.payload, referee);
        if (st) analyzer.add_referee(referee);
        if (st && extras != nullptr) extras->referee.add(referee);
        break;
      case ssl_log::kKickscopeTelemetry:
        if (extras == nullptr) break;
        st = decoder.decode_telemetry(rec.payload, telemetry);
        if (st) extras->velocity.add_telemetry(telemetry);
        break;
      case ssl_log::kTracker2020:
        st = decoder.decode_tracker(rec.payload, tracked);
        if (st) analyzer.add_tracked(tracked);
        break;
      default:
        break;
    }
    if (!st) problems.push_back(path + ":" + std::to_string(rec.offset) + ": " + st.error().message);
  }
  if (reader->end() != ssl_log::ReadEnd::kEndOfFile && reader->error()) problems.push_back(reader->error()->message);
  if (sink_error) throw std::runtime_error(sink_error->message);  // the database failed: an environment failure
  return analyzer.finish();
}

namespace {

/// One log's analysis, done before (parallel import) or while (sequential import) its match is stored.
struct ImportJob {
  std::string path;
  Result<std::string> digest = Error{""};
  std::vector<std::string> problems;
  Result<analysis::MatchResult> result = Error{""};
  LogExtras extras;
};

/// Analyses one log without a database (tracked samples stay in the result): the work of one thread.
std::unique_ptr<ImportJob> analyse_job(const std::string& path, const analysis::AnalysisConfig& config) {
  auto job = std::make_unique<ImportJob>();
  job->path = path;
  job->digest = analysis::sha256_file(path);
  if (job->digest) job->result = analyze_log(path, config, job->problems, nullptr, &job->extras);
  return job;
}

/// Stores one log as a match: in one transaction with its referee statistics and velocity tracking. With
/// `config`, the log is analysed now and its tracked samples stream into the database; without, `job` holds
/// the finished analysis. Returns the worst exit code, or nullopt after an environment failure (printed).
std::optional<int> store_job(analysis::MatchDatabase& db, ImportJob& job, const analysis::AnalysisConfig* config) {
  const std::string& f = job.path;
  if (config != nullptr) job.digest = analysis::sha256_file(f);
  if (!job.digest) {
    std::fprintf(stderr, "%s\n", job.digest.error().message.c_str());
    return kExitUnreadable;
  }
  const analysis::MatchSource source{std::filesystem::path(f).filename().string(), *job.digest, KICKSCOPE_VERSION};
  auto writer = db.begin_match(source);
  if (!writer) {
    std::fprintf(stderr, "%s\n", writer.error().message.c_str());
    return std::nullopt;
  }
  if (config != nullptr) job.result = analyze_log(f, *config, job.problems, &*writer, &job.extras);
  for (const auto& p : job.problems) std::fprintf(stderr, "%s\n", p.c_str());
  if (!job.result) {
    std::fprintf(stderr, "%s\n", job.result.error().message.c_str());
    return kExitUnreadable;  // the writer rolls back: nothing of this log is stored
  }
  auto store_extras = [&](int64_t match_id) -> Status {
    if (auto s = analysis::store_referee_stats(db, match_id, job.extras.referee.finish()); !s) {
      return Error{f + ": referee statistics: " + s.error().message};
    }
    if (auto s = analysis::prune_referee_stats(db); !s) return Error{f + ": referee statistics: " + s.error().message};
    if (auto v = job.extras.velocity.store(db, match_id); !v) {
      return Error{f + ": velocity tracking: " + v.error().message};
    }
    return Ok{};
  };
  auto id = writer->finish(*job.result, store_extras);
  if (!id) {
    std::fprintf(stderr, "%s\n", id.error().message.c_str());
    return std::nullopt;
  }
  const auto& r = *job.result;
  std::printf("%s: match %lld: %s %u:%u %s, %zu kicks, %zu passes, %zu shots, %zu goals, %zu attack starts\n",
              f.c_str(), static_cast<long long>(*id), r.info.yellow_name.c_str(), r.info.yellow_score,
              r.info.blue_score, r.info.blue_name.c_str(), r.kicks.size(), r.passes.size(), r.shots.size(),
              r.goals.size(), r.attack_starts.size());
  std::fflush(stdout);
  return job.problems.empty() ? kExitOk : kExitInputProblems;
}

}  // namespace

int cmd_import(const Args& args) {
  namespace po = boost::program_options;
  std::vector<std::string> files;
  std::string db_path, config_path;
  int jobs = 1;
  po::options_description opts("kickscope import LOG... --db FILE [options]");
  opts.add_options()("help,h", "show this help")("db", po::value<std::string>(&db_path), "match database (created)")(
      "config", po::value<std::string>(&config_path), "analysis thresholds (JSON, see data/analysis/)")(
      "jobs,j", po::value<int>(&jobs)->default_value(1),
      "analyse this many logs at once (0: one per CPU); matches are stored one by one, in the order given")(
      "log", po::value<std::vector<std::string>>(&files), "log files (.log or .log.gz)");
  po::positional_options_description pos;
  pos.add("log", -1);
  po::variables_map vm;
  if (auto rc = parse_options("import", args, opts, vm, &pos)) return *rc;
  if (files.empty() || db_path.empty()) {
    std::fprintf(stderr, "kickscope import: need LOG... and --db FILE (see --help)\n");
    return kExitUsage;
  }
  if (jobs < 0) {
    std::fprintf(stderr, "kickscope import: --jobs must be 0 or more, not %d\n", jobs);
    return kExitUsage;
  }
  if (jobs == 0) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  analysis::AnalysisConfig config;
  if (!config_path.empty()) {
    auto c = analysis::load_config(config_path);
    if (!c) {
      std::fprintf(stderr, "%s\n", c.error().message.c_str());
      return kExitUsage;
    }
    config = *c;
  }
  auto db = analysis::MatchDatabase::open(db_path);
  if (!db) {
    std::fprintf(stderr, "%s\n", db.error().message.c_str());
    return kExitFailure;
  }
  int rc = kExitOk;
  if (jobs == 1 || files.size() == 1) {
    // Streaming: tracked samples go to the database as they are taken (memory independent of the log length).
    for (const auto& f : files) {
      ImportJob job;
      job.path = f;
      const auto code = store_job(*db, job, &config);
      if (!code) return kExitFailure;
      rc = std::max(rc, *code);
    }
    return rc;
  }
  // Parallel: up to `jobs` logs are analysed at once while the finished ones are stored in input order (SQLite
  // has one writer), so at most `jobs` + 1 analyses are held in memory.
  std::vector<std::future<std::unique_ptr<ImportJob>>> pending(files.size());
  const auto launch = [&](size_t i) {
    if (i < files.size()) pending[i] = std::async(std::launch::async, analyse_job, files[i], config);
  };
  for (size_t i = 0; i < static_cast<size_t>(jobs); ++i) launch(i);
  for (size_t i = 0; i < files.size(); ++i) {
    std::unique_ptr<ImportJob> job = pending[i].get();
    launch(i + static_cast<size_t>(jobs));
    const auto code = store_job(*db, *job, nullptr);
    if (!code) {
      for (size_t k = i + 1; k < files.size(); ++k) {
        if (pending[k].valid()) pending[k].wait();
      }
      return kExitFailure;
    }
    rc = std::max(rc, *code);
  }
  return rc;
}

}  // namespace kickscope::cli
