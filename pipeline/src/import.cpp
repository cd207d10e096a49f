// Logs analysed and stored as matches (see kickscope/pipeline/import.h).
#include "kickscope/pipeline/import.h"

#include <sys/resource.h>
#include <sys/types.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kickscope/analyzer/referee_stats_db.h"
#include "kickscope/analyzer/robot_commands_db.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/platform/trace.h"
#include "log_analysis.h"

namespace kickscope::pipeline {

namespace {

/// SHA-256 of the files' bytes one after the other (a dataset's identity).
Result<std::string> sha256_files(const std::vector<std::string>& files) {
  analysis::Sha256 digest;
  std::vector<uint8_t> buffer(size_t{1} << 16);
  for (const auto& f : files) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> in(std::fopen(f.c_str(), "rb"), &std::fclose);
    if (!in) return Error{f + ": cannot open the file"};
    size_t n = 0;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), in.get())) > 0) digest.update({buffer.data(), n});
    if (std::ferror(in.get())) return Error{f + ": read error"};
  }
  return digest.hex();
}

ImportJob job_of(const ImportSource& source, std::optional<size_t> velocity_rows_held) {
  ImportJob job;
  job.path = source.path;
  job.dataset = source.dataset;
  job.extras = std::make_unique<LogExtras>();
  if (velocity_rows_held) job.extras->velocity.set_rows_held(*velocity_rows_held);
  return job;
}

/// Analyses one log or dataset without a database (its samples wait in a spool): the work of one thread of a
/// parallel import.
std::unique_ptr<ImportJob> analyse_job(const ImportSource& source, const analysis::AnalysisConfig& config,
                                       std::optional<size_t> velocity_rows_held) {
  auto job = std::make_unique<ImportJob>(job_of(source, velocity_rows_held));
  job->samples = std::make_unique<SampleSpool>();
  if (job->dataset) {
    analyze_dataset(*job, config, job->samples.get());
    if (job->result) job->digest = sha256_files(job->dataset_files);
  } else {
    analyze(*job, config, job->samples.get());
    if (job->result) job->digest = analysis::sha256_file(job->path);
  }
  return job;
}

/// Stores one log's referee statistics and velocity tracking with its match (called inside its transaction).
Status store_extras(analysis::MatchDatabase& db, int64_t match_id, ImportJob& job, const ImportProgress& progress) {
  const std::string& f = job.path;
  if (auto s = analysis::store_referee_stats(db, match_id, job.extras->referee.finish()); !s) {
    return Error{f + ": referee statistics: " + s.error().message};
  }
  if (auto s = analysis::prune_referee_stats(db); !s) return Error{f + ": referee statistics: " + s.error().message};
  if (job.dataset) {
    Status st = job.commands.replay([&](const std::function<bool(RobotCommand&)>& next) {
      return analysis::store_robot_commands(db, match_id, next);
    });
    if (!st) return Error{f + ": robot commands: " + st.error().message};
  }
  auto v = job.extras->velocity.store(db, match_id);
  if (!v) return Error{f + ": velocity tracking: " + v.error().message};
  for (const auto& note : v->notes) {
    job.problems.push_back(f + ": velocity tracking: " + note);
    if (progress.problem) progress.problem(job.problems.back());
  }
  return Ok{};
}

/// Stores one log as a match: in one transaction with its referee statistics and velocity tracking. With
/// `config`, the log is analysed now and its tracked samples stream into the database; without, `job` holds
/// the finished analysis. An error is an environment failure.
Result<ImportedLog> store_job(analysis::MatchDatabase& db, ImportJob& job, const analysis::AnalysisConfig* config,
                              const ImportProgress& progress) {
  const std::string& f = job.path;
  const auto say = [&](const std::string& message) {
    if (progress.problem) progress.problem(message);
  };
  // Streaming, the file's digest is computed on another thread while the log is analysed: for a plain log by
  // the thread that reads it for the decoder (log_analysis.cpp), for a compressed one by a thread of its own.
  analysis::Sha256 plain_digest;
  const bool plain = config != nullptr && !job.dataset && !ssl_log::is_gzip_file(f);
  std::future<Result<std::string>> digest;
  // The compressed log's digest thread runs at a lower priority: on a machine with fewer cores than busy
  // threads the inflater, the analysis and the database writer go first, and the digest fills the gaps (it is
  // done long before them anyway).
  if (config != nullptr && !plain && !job.dataset) {
    digest = std::async(std::launch::async, [&f] {
      ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 10);  // Linux: this thread only
      return analysis::sha256_file(f);
    });
  }
  const bool analysed = config == nullptr;
  const std::string name = job.dataset ? job.dataset->name : std::filesystem::path(f).filename().string();
  const analysis::MatchSource source{name, analysed && job.digest ? *job.digest : std::string(), KICKSCOPE_VERSION};
  auto writer = db.begin_match(source);
  if (!writer) return writer.error();
  trace("match begun");
  if (!analysed && job.dataset) {
    analyze_dataset(job, *config, &*writer);
    if (job.result) job.digest = sha256_files(job.dataset_files);
  } else if (!analysed) {
    analyze(job, *config, &*writer, plain ? &plain_digest : nullptr);
    // The reader read the file to its end, or stopped early (a corrupt record): then the rest is read here.
    job.digest = plain ? analysis::sha256_file_rest(f, plain_digest) : digest.get();
    trace("digest done");
  }
  if (progress.note) {
    for (const auto& n : job.notes) progress.note(n);
  }
  for (const auto& p : job.problems) say(p);
  ImportedLog log{f, LogOutcome::kUnreadable, 0};
  if (!job.result) {
    say(job.result.error().message);
    return log;  // the writer rolls back: nothing of this log is stored
  }
  if (!job.digest) {
    say(job.digest.error().message);
    return log;
  }
  if (!analysed) writer->set_sha256(*job.digest);
  if (job.samples) {
    if (Status st = job.samples->replay(*writer); !st) return Error{f + ": " + st.error().message};
    job.samples.reset();
  }
  auto id = writer->finish(*job.result, [&](int64_t match_id) {
    Status st = store_extras(db, match_id, job, progress);
    trace("extras stored");
    return st;
  });
  if (!id) return id.error();
  trace("committed");
  log.match_id = *id;
  log.outcome = job.problems.empty() ? LogOutcome::kStored : LogOutcome::kStoredWithProblems;
  if (progress.stored) progress.stored(log, *job.result);
  return log;
}

}  // namespace

LogAnalysis analyze_log(const std::string& path, const analysis::AnalysisConfig& config) {
  ImportJob job;
  job.path = path;
  analyze(job, config, std::monostate{});
  return LogAnalysis{std::move(job.result), std::move(job.problems)};
}

Result<ImportSource> source_of(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec)) return ImportSource{path, std::nullopt};
  auto spec = csv::detect_preset(path);
  if (!spec) {
    return Error{path +
                 ": a folder of no known dataset layout (RobôCIn: kickEvent*_raw_ball.csv, ...); describe it "
                 "in a dataset file (--dataset FILE, see docs/datasets.md)"};
  }
  return ImportSource{path, std::move(spec)};
}

Result<std::vector<ImportedLog>> import_logs(analysis::MatchDatabase& db, std::span<const ImportSource> paths,
                                             const ImportOptions& options, const ImportProgress& progress) {
  std::vector<ImportedLog> logs;
  const size_t jobs = static_cast<size_t>(std::max(1, options.jobs));
  if (jobs == 1 || paths.size() == 1) {
    // Streaming: tracked samples go to the database as they are taken (memory independent of the log length).
    for (const auto& f : paths) {
      ImportJob job = job_of(f, options.velocity_rows_held);
      auto log = store_job(db, job, &options.config, progress);
      if (!log) return log.error();
      logs.push_back(std::move(*log));
    }
    return logs;
  }
  // Parallel: up to `jobs` logs are analysed at once while the finished ones are stored in input order (SQLite
  // has one writer), so at most `jobs` + 1 analyses are held; their samples wait in temporary files.
  std::vector<std::future<std::unique_ptr<ImportJob>>> pending(paths.size());
  const auto launch = [&](size_t i) {
    if (i < paths.size())
      pending[i] = std::async(std::launch::async, analyse_job, paths[i], options.config, options.velocity_rows_held);
  };
  for (size_t i = 0; i < jobs; ++i) launch(i);
  for (size_t i = 0; i < paths.size(); ++i) {
    std::unique_ptr<ImportJob> job = pending[i].get();
    launch(i + jobs);
    auto log = store_job(db, *job, nullptr, progress);
    if (!log) {
      for (size_t k = i + 1; k < paths.size(); ++k) {
        if (pending[k].valid()) pending[k].wait();
      }
      return log.error();
    }
    logs.push_back(std::move(*log));
  }
  return logs;
}

std::string stored_match_line(const ImportedLog& log, const analysis::MatchResult& r) {
  const auto n = [](size_t count) { return std::to_string(count); };
  return log.path + ": match " + std::to_string(log.match_id) + ": " + r.info.yellow_name + " " +
         std::to_string(r.info.yellow_score) + ":" + std::to_string(r.info.blue_score) + " " + r.info.blue_name + ", " +
         n(r.kicks.size()) + " kicks, " + n(r.passes.size()) + " passes, " + n(r.shots.size()) + " shots, " +
         n(r.goals.size()) + " goals, " + n(r.attack_starts.size()) + " attack starts";
}

}  // namespace kickscope::pipeline
