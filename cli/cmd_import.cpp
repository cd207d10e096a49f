// `kickscope import LOG... --db FILE [--config FILE] [-j N]`: decode, analyse and store matches in the database.
#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/program_options.hpp>
#include <cassert>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <filesystem>
#include <future>
#include <iostream>
#include <iterator>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <vector>

#include "commands.h"
#include "kickscope/analyzer/match_analyzer.h"
#include "kickscope/analyzer/match_db.h"
#include "kickscope/analyzer/referee_stats_db.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "options.h"
#include "velocity_import.h"

namespace kickscope::cli {

namespace {

/// One decoded record of the kinds the analysis reads.
struct DecodedRecord {
  /// kTrackedRaw: a tracker packet left for the analysis thread to decode (see DecodingReader).
  enum class Kind : uint8_t { kVision, kReferee, kTelemetry, kTracked, kTrackedRaw };
  Kind kind = Kind::kVision;
  uint64_t offset = 0;  ///< of the record in the log
  VisionPacket vision;
  RefereeMessage referee;
  std::vector<RobotTelemetry> telemetry;
  TrackedFrame tracked;
  /// A detection decoded without its objects keeps its payload here, so that the analysis thread can decode
  /// them after all when its own gate needs them; a kTrackedRaw record keeps the packet here.
  std::vector<uint8_t> payload;
  bool objects_dropped = false;
};

/// A problem met while reading, with the log offset it belongs to (the order in which problems are printed).
struct Problem {
  uint64_t offset = 0;
  std::string message;
};

/// Records travel from the decoding thread to the analysis in batches; batches are recycled so their slots keep
/// their allocations. At most kQueuedBatches are in flight, so memory stays bounded.
struct DecodedBatch {
  std::vector<DecodedRecord> records;
  size_t used = 0;
};

constexpr size_t kBatchRecords = 128;
constexpr size_t kQueuedBatches = 8;
constexpr size_t kKeptPayloadBytes = size_t{64} << 10;

/// A hand-over of batches between two threads, holding at most `capacity` (nullptr ends the stream). A waiting
/// consumer is woken once `wake_at` batches are there (or the stream ends), not for each one: every wake-up of
/// the consumer can preempt the producer on its core.
class BatchQueue {
 public:
  BatchQueue(size_t capacity, size_t wake_at) : capacity_(capacity), wake_at_(std::min(wake_at, capacity)) {}
  void push(std::unique_ptr<DecodedBatch> batch) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return items_.size() < capacity_; });
    const bool last = batch == nullptr;
    items_.push_back(std::move(batch));
    const bool wake = last || items_.size() >= wake_at_;
    lock.unlock();
    if (wake) changed_.notify_all();
  }
  std::unique_ptr<DecodedBatch> pop() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return !items_.empty(); });
    auto batch = std::move(items_.front());
    items_.pop_front();
    lock.unlock();
    changed_.notify_all();
    return batch;
  }
  /// A batch for reuse, or a fresh one when none is free (never waits).
  std::unique_ptr<DecodedBatch> try_pop() {
    std::lock_guard lock(mutex_);
    if (items_.empty()) return std::make_unique<DecodedBatch>();
    auto batch = std::move(items_.front());
    items_.pop_front();
    return batch;
  }

 private:
  size_t capacity_;
  size_t wake_at_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::unique_ptr<DecodedBatch>> items_;
};

/// Reads and decodes the log (container, protobuf, conversion to SI) in batches: on its own thread for a plain
/// log, so the analysis thread only analyses; on the caller's thread for a gzip log, whose inflating already
/// has a thread of its own (a third busy thread costs more in hand-over than it gains on two cores). Problems
/// ("path:offset: message") are kept in log order.
///
/// On its own thread it is the busier of the two, so it leaves every second tracker packet undecoded (kTrackedRaw)
/// for the analysis thread. Its gate then misses those frames and may guess wrong about a detection's objects;
/// the analysis thread, whose gate sees every frame, decodes the kept payload of such a detection again.
class DecodingReader {
 public:
  DecodingReader(std::string path, ssl_log::LogReader reader, const analysis::TrackingConfig& tracking, bool telemetry,
                 bool threaded)
      : path_(std::move(path)), reader_(std::move(reader)), gate_(tracking), telemetry_(telemetry), defer_(threaded) {
    if (threaded) thread_ = std::thread([this] { run(); });
  }
  DecodingReader(const DecodingReader&) = delete;
  DecodingReader& operator=(const DecodingReader&) = delete;
  ~DecodingReader() {
    if (!thread_.joinable()) return;
    stop_ = true;
    // Drain until the producer has ended, so it never waits on a full queue that nobody empties.
    while (!ended_) {
      if (auto batch = full_.pop(); batch == nullptr) ended_ = true;
    }
    thread_.join();
  }

  /// The next batch, or nullptr at the end of the log. Give it back with recycle().
  std::unique_ptr<DecodedBatch> next() {
    if (ended_) return nullptr;
    if (!thread_.joinable()) {
      auto batch = free_.try_pop();
      if (!fill(*batch)) ended_ = true;
      if (batch->used > 0) return batch;
      return nullptr;
    }
    auto batch = full_.pop();
    if (batch == nullptr) {
      ended_ = true;
      thread_.join();
      if (failure_) std::rethrow_exception(failure_);
    }
    return batch;
  }
  void recycle(std::unique_ptr<DecodedBatch> batch) {
    // A slot keeps its payload's capacity for the next record, but not that of an outsized one (a record may
    // claim up to the reader's 64 MiB limit): memory stays bounded by what typical records need.
    for (size_t i = 0; i < batch->used; ++i) {
      if (batch->records[i].payload.capacity() > kKeptPayloadBytes)
        std::vector<uint8_t>().swap(batch->records[i].payload);
    }
    batch->used = 0;
    free_.push(std::move(batch));
  }
  /// After next() returned nullptr: every problem met, in log order.
  std::vector<Problem>& problems() { return problems_; }

 private:
  void run() {
    try {
      for (;;) {
        auto batch = free_.try_pop();
        const bool more = !stop_ && fill(*batch);
        if (batch->used > 0) full_.push(std::move(batch));
        if (!more) break;
      }
    } catch (...) {
      failure_ = std::current_exception();
    }
    full_.push(nullptr);
  }

  /// Decodes records into `batch` until it is full (true) or the log has ended (false).
  bool fill(DecodedBatch& batch) {
    while (batch.used < kBatchRecords) {
      if (!reader_.next(rec_)) {
        if (reader_.end() != ssl_log::ReadEnd::kEndOfFile && reader_.error()) {
          problems_.push_back({UINT64_MAX, reader_.error()->message});
        }
        return false;
      }
      if (batch.used == batch.records.size()) batch.records.emplace_back();
      DecodedRecord& d = batch.records[batch.used];
      d.offset = rec_.offset;
      d.objects_dropped = false;
      Status st = Ok{};
      bool keep = true;
      switch (rec_.type) {
        case ssl_log::kVision2010:
          d.kind = DecodedRecord::Kind::kVision;
          st = decoder_.decode_vision(rec_.payload, true, d.vision);
          if (st && d.vision.detection) tracker_drove_last_ = gate_.on_detection(d.vision.detection->t_capture_s);
          break;
        case ssl_log::kVision2014:
          d.kind = DecodedRecord::Kind::kVision;
          st = decode_detection(d);
          break;
        case ssl_log::kRefbox2013:
          d.kind = DecodedRecord::Kind::kReferee;
          st = decoder_.decode_referee(rec_.payload, d.referee);
          break;
        case ssl_log::kKickscopeTelemetry:
          keep = telemetry_;
          d.kind = DecodedRecord::Kind::kTelemetry;
          if (keep) st = decoder_.decode_telemetry(rec_.payload, d.telemetry);
          if (keep && st && !d.telemetry.empty()) velocity_wants_detections_ = true;
          break;
        case ssl_log::kTracker2020:
          if (defer_ && (tracker_records_++ & 1) != 0) {
            d.kind = DecodedRecord::Kind::kTrackedRaw;
            d.payload.assign(rec_.payload.begin(), rec_.payload.end());
            break;
          }
          d.kind = DecodedRecord::Kind::kTracked;
          st = decoder_.decode_tracker(rec_.payload, d.tracked);
          if (st) gate_.on_tracked(d.tracked);
          break;
        default:
          keep = false;
          break;
      }
      if (!st)
        problems_.push_back({rec_.offset, path_ + ":" + std::to_string(rec_.offset) + ": " + st.error().message});
      if (st && keep) ++batch.used;
    }
    return true;
  }

  /// A type-4 packet, with the detection's objects left undecoded while nobody would use them: the tracker
  /// drives the analysis (a gate fed like the analyzer's decides alike) and velocity tracking has no
  /// telemetry yet (it keeps poses only after the first telemetry: the same rule as VelocityCollector's).
  /// The frame's time is known only after decoding, so the gate's answer for the previous detection picks the
  /// decoder; a wrong guess (at a switch between tracker and raw detections) costs one second decode.
  Status decode_detection(DecodedRecord& d) {
    VisionPacket& out = d.vision;
    const bool quick = tracker_drove_last_ && !velocity_wants_detections_;
    Status st =
        quick ? decoder_.decode_vision_frame_only(rec_.payload, out) : decoder_.decode_vision(rec_.payload, false, out);
    if (!st || !out.detection) return st;
    tracker_drove_last_ = gate_.on_detection(out.detection->t_capture_s);
    const bool objects_needed = !tracker_drove_last_ || velocity_wants_detections_;
    const bool objects_missing = quick && out.detection->robots.empty() && out.detection->balls.empty();
    if (objects_needed && objects_missing) return decoder_.decode_vision(rec_.payload, false, out);
    if (objects_missing && defer_) {
      d.objects_dropped = true;
      d.payload.assign(rec_.payload.begin(), rec_.payload.end());
    }
    return st;
  }

  std::string path_;
  ssl_log::LogReader reader_;
  analysis::TrackerGate gate_;
  bool tracker_drove_last_ = false;  ///< the gate's answer for the previous detection frame
  bool velocity_wants_detections_ = false;
  bool telemetry_;
  bool defer_;  ///< leave every second tracker packet to the analysis thread
  uint64_t tracker_records_ = 0;
  ssl_log::MessageDecoder decoder_;
  ssl_log::Record rec_;
  BatchQueue full_{kQueuedBatches, kQueuedBatches / 2};
  BatchQueue free_{kQueuedBatches + 2, 1};  ///< never full: at most kQueuedBatches + 2 batches exist
  std::vector<Problem> problems_;           ///< written by the decoding thread; read after it has ended
  std::exception_ptr failure_;
  std::atomic<bool> stop_{false};
  bool ended_ = false;
  std::thread thread_;
};

}  // namespace

/// The tracked and offside samples of a finished analysis that waits for its turn to be stored (parallel import),
/// in unnamed temporary files instead of memory: a 90-minute match has 1.2 million of them (about 60 MB), and
/// `import -j N` holds up to N + 1 analyses. Adding never fails; a failure of the files is reported by replay().
class SampleSpool {
 public:
  void add(const analysis::TrackedSample& s) {
    put(tracked_,
        TrackedRow{s.t_s, s.pos_m.x(), s.pos_m.y(), s.vel_mps.x(), s.vel_mps.y(), s.id, static_cast<int32_t>(s.team)});
  }
  void add(const analysis::OffsideSample& o) {
    put(offside_, OffsideRow{o.t_s, o.line_x_m, static_cast<int32_t>(o.defending)});
  }
  /// Feeds every sample to `writer`, each kind in the order added, and frees the files; the first error of the
  /// files or of the writer.
  Status replay(analysis::MatchWriter& writer) {
    if (failure_) return Error{"cannot keep the samples in a temporary file: " + *failure_};
    Status st = drain<TrackedRow>(tracked_, [&](const TrackedRow& r) {
      return writer.add_tracked(analysis::TrackedSample{r.t_s, static_cast<TeamColor>(r.team), r.id, Vec2(r.x_m, r.y_m),
                                                        Vec2(r.vx_mps, r.vy_mps)});
    });
    if (!st) return st;
    return drain<OffsideRow>(offside_, [&](const OffsideRow& r) {
      return writer.add_offside(analysis::OffsideSample{r.t_s, static_cast<TeamColor>(r.defending), r.line_x_m});
    });
  }

 private:
  // The samples as plain rows: every value as it was (the doubles bit for bit).
  struct TrackedRow {
    double t_s, x_m, y_m, vx_mps, vy_mps;
    uint32_t id;
    int32_t team;
  };
  struct OffsideRow {
    double t_s, line_x_m;
    int32_t defending;
  };
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  struct File {
    std::unique_ptr<std::FILE, Closer> file;
    uint64_t count = 0;
  };

  template <class Row>
  void put(File& f, const Row& row) {
    if (failure_) return;
    if (!f.file) f.file.reset(std::tmpfile());
    if (!f.file || std::fwrite(&row, sizeof row, 1, f.file.get()) != 1) {
      failure_ = std::strerror(errno);
      return;
    }
    ++f.count;
  }

  template <class Row, class Feed>
  static Status drain(File& f, Feed&& feed) {
    if (!f.file) return Ok{};
    if (std::fflush(f.file.get()) != 0 || std::fseek(f.file.get(), 0, SEEK_SET) != 0) {
      return Error{std::string("cannot read the samples back from a temporary file: ") + std::strerror(errno)};
    }
    std::vector<Row> chunk(4096);
    for (uint64_t left = f.count; left > 0;) {
      const size_t n = static_cast<size_t>(std::min<uint64_t>(left, chunk.size()));
      if (std::fread(chunk.data(), sizeof(Row), n, f.file.get()) != n) {
        return Error{"cannot read the samples back from a temporary file: it is shorter than written"};
      }
      for (size_t i = 0; i < n; ++i) {
        if (Status st = feed(chunk[i]); !st) return st;
      }
      left -= n;
    }
    f.file.reset();
    return Ok{};
  }

  File tracked_;
  File offside_;
  std::optional<std::string> failure_;
};

namespace {

/// Seconds for a message: one decimal, or three digits and an exponent for a time far off (a bad timestamp can
/// lie 1e300 s away, and 300 digits would bury the message).
std::string seconds_text(double s) {
  char text[32];
  std::snprintf(text, sizeof text, std::abs(s) < 1e9 ? "%.1f" : "%.3g", s);
  return text;
}

}  // namespace

/// Reads one log and feeds its vision, referee and tracker records to a MatchAnalyzer, in log order (see
/// DecodingReader for the threads). Undecodable records are skipped and reported in `problems`
/// ("path:offset: message"); a log that cannot be opened is an error.
/// With a `writer`, tracked and offside samples stream into it as they are taken (memory independent of the log
/// length, and the inserts overlap the analysis).
/// With `extras`, the same pass also feeds the referee statistics and the velocity tracking.
Result<analysis::MatchResult> analyze_log(const std::string& path, const analysis::AnalysisConfig& config,
                                          std::vector<std::string>& problems, analysis::MatchWriter* writer,
                                          LogExtras* extras, analysis::Sha256* file_digest, SampleSpool* spool) {
  ssl_log::ReaderOptions options;
  if (file_digest != nullptr) {
    // A plain log is read on a thread of its own that also feeds the digest: the file is read once, and the
    // decoding thread takes its records from that thread's buffers without a copy.
    options.background_read = true;
    options.on_file_bytes = [file_digest](std::span<const uint8_t> bytes) { file_digest->update(bytes); };
  }
  auto reader = ssl_log::LogReader::open(path, options);
  if (!reader) return reader.error();
  analysis::MatchAnalyzer analyzer(config);
  std::optional<Error> sink_error;
  if (writer != nullptr) {
    analyzer.set_tracked_sink([&](const analysis::TrackedSample& s) {
      if (sink_error) return;
      if (Status st = writer->add_tracked(s); !st) sink_error = st.error();
    });
    analyzer.set_offside_sink([&](const analysis::OffsideSample& o) {
      if (sink_error) return;
      if (Status st = writer->add_offside(o); !st) sink_error = st.error();
    });
  } else if (spool != nullptr) {
    analyzer.set_tracked_sink([spool](const analysis::TrackedSample& s) { spool->add(s); });
    analyzer.set_offside_sink([spool](const analysis::OffsideSample& o) { spool->add(o); });
  }
  const bool threaded = !reader->compressed();
  DecodingReader decoded(path, std::move(*reader), config.tracking, extras != nullptr, threaded);
  // What this thread decodes itself (kTrackedRaw, and the objects of a detection the decoding thread dropped
  // on a wrong guess), and a gate fed exactly like the analyzer's own, which says when the objects are needed.
  analysis::TrackerGate gate(config.tracking);
  bool velocity_has_telemetry = false;  // VelocityCollector's rule: poses are kept after the first telemetry
  ssl_log::MessageDecoder decoder;
  VisionPacket redecoded;
  TrackedFrame tracked;
  std::vector<Problem> late_problems;
  while (auto batch = decoded.next()) {
    for (size_t i = 0; i < batch->used; ++i) {
      const DecodedRecord& d = batch->records[i];
      switch (d.kind) {
        case DecodedRecord::Kind::kVision: {
          const VisionPacket* v = &d.vision;
          if (v->detection) {
            const bool tracker_drives = gate.on_detection(v->detection->t_capture_s);
            const bool objects_needed = !tracker_drives || (extras != nullptr && velocity_has_telemetry);
            if (d.objects_dropped && objects_needed) {
              // The quick scan accepted the objects, so the full decode does too.
              Status st = decoder.decode_vision(d.payload, false, redecoded);
              assert(st);
              if (st) v = &redecoded;
            }
          }
          if (v->geometry) analyzer.add_geometry(*v->geometry);
          if (v->detection) analyzer.add_detection(*v->detection);
          if (v->detection && extras != nullptr) extras->velocity.add_detection(*v->detection);
          break;
        }
        case DecodedRecord::Kind::kReferee:
          // The referee statistics count what the analysis counts (not a replayed stretch of a joined log).
          if (analyzer.add_referee(d.referee) && extras != nullptr) extras->referee.add(d.referee);
          break;
        case DecodedRecord::Kind::kTelemetry:
          velocity_has_telemetry = velocity_has_telemetry || !d.telemetry.empty();
          if (extras != nullptr) extras->velocity.add_telemetry(d.telemetry);
          break;
        case DecodedRecord::Kind::kTracked:
          gate.on_tracked(d.tracked);
          analyzer.add_tracked(d.tracked);
          break;
        case DecodedRecord::Kind::kTrackedRaw:
          if (Status st = decoder.decode_tracker(d.payload, tracked); !st) {
            late_problems.push_back({d.offset, path + ":" + std::to_string(d.offset) + ": " + st.error().message});
          } else {
            gate.on_tracked(tracked);
            analyzer.add_tracked(tracked);
          }
          break;
      }
    }
    decoded.recycle(std::move(batch));
  }
  // Both lists are in log order; merged, the problems are too.
  std::vector<Problem> all;
  std::merge(decoded.problems().begin(), decoded.problems().end(), late_problems.begin(), late_problems.end(),
             std::back_inserter(all), [](const Problem& a, const Problem& b) { return a.offset < b.offset; });
  for (auto& p : all) problems.push_back(std::move(p.message));
  if (sink_error) throw std::runtime_error(sink_error->message);  // the database failed: an environment failure
  analysis::MatchResult result = analyzer.finish();
  // A clock that went back, or single frames far ahead of it (see MatchAnalyzer): what was skipped. The referee
  // has a clock of its own.
  const auto& st = result.stats;
  if (st.frames_back_in_time > 0) {
    problems.push_back(path + ": the log's clock went back (by up to " + seconds_text(st.largest_step_back_s) +
                       " s, first " + seconds_text(st.first_step_back_t_s - result.info.t_first_s) +
                       " s into the log): " + std::to_string(st.frames_back_in_time) +
                       " frames before the latest analysed one were skipped");
  }
  if (st.frames_far_ahead > 0) {
    problems.push_back(path + ": " + std::to_string(st.frames_far_ahead) +
                       " frames lay far ahead of the log's clock (by up to " + seconds_text(st.largest_far_ahead_s) +
                       " s, first " + seconds_text(st.first_far_ahead_t_s - result.info.t_first_s) +
                       " s into the log) and no frame after them followed: they were skipped as bad timestamps");
  }
  if (st.referee_far_ahead > 0) {
    problems.push_back(path + ": " + std::to_string(st.referee_far_ahead) +
                       " referee messages lay far ahead of the referee's clock and no message after them followed: "
                       "their content was used, their time was not");
  }
  if (st.referee_back_in_time > 0) {
    problems.push_back(path + ": the referee's clock went back: " + std::to_string(st.referee_back_in_time) +
                       " referee messages before the latest analysed one were skipped");
  }
  return result;
}

namespace {

/// One log's analysis, done before (parallel import) or while (sequential import) its match is stored.
struct ImportJob {
  std::string path;
  Result<std::string> digest = Error{""};
  std::vector<std::string> problems;
  Result<analysis::MatchResult> result = Error{""};
  LogExtras extras;
  std::unique_ptr<SampleSpool> samples;  ///< a parallel import's samples, until the match is stored
};

/// Analyses one log without a database (its samples wait in a spool): the work of one thread.
std::unique_ptr<ImportJob> analyse_job(const std::string& path, const analysis::AnalysisConfig& config) {
  auto job = std::make_unique<ImportJob>();
  job->path = path;
  job->samples = std::make_unique<SampleSpool>();
  job->result = analyze_log(path, config, job->problems, nullptr, &job->extras, nullptr, job->samples.get());
  if (job->result) job->digest = analysis::sha256_file(path);
  return job;
}

/// Stores one log as a match: in one transaction with its referee statistics and velocity tracking. With
/// `config`, the log is analysed now and its tracked samples stream into the database; without, `job` holds
/// the finished analysis. Returns the worst exit code, or nullopt after an environment failure (printed).
std::optional<int> store_job(analysis::MatchDatabase& db, ImportJob& job, const analysis::AnalysisConfig* config) {
  const std::string& f = job.path;
  // Streaming, the file's digest is computed on another thread while the log is analysed: for a plain log by
  // the thread that reads it for the decoder (analyze_log), for a compressed one by a thread of its own.
  analysis::Sha256 plain_digest;
  const bool plain = config != nullptr && !ssl_log::is_gzip_file(f);
  std::future<Result<std::string>> digest;
  // The compressed log's digest thread runs at a lower priority: on a machine with fewer cores than busy
  // threads the inflater, the analysis and the database writer go first, and the digest fills the gaps (it is
  // done long before them anyway).
  if (config != nullptr && !plain) {
    digest = std::async(std::launch::async, [&f] {
      ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 10);  // Linux: this thread only
      return analysis::sha256_file(f);
    });
  }
  const bool analysed = config == nullptr;
  const analysis::MatchSource source{std::filesystem::path(f).filename().string(),
                                     analysed && job.digest ? *job.digest : std::string(), KICKSCOPE_VERSION};
  auto writer = db.begin_match(source);
  if (!writer) {
    std::fprintf(stderr, "%s\n", writer.error().message.c_str());
    return std::nullopt;
  }
  if (!analysed) {
    job.result = analyze_log(f, *config, job.problems, &*writer, &job.extras, plain ? &plain_digest : nullptr);
    // The reader read the file to its end, or stopped early (a corrupt record): then the rest is read here.
    job.digest = plain ? analysis::sha256_file_rest(f, plain_digest) : digest.get();
  }
  for (const auto& p : job.problems) std::fprintf(stderr, "%s\n", p.c_str());
  if (!job.result) {
    std::fprintf(stderr, "%s\n", job.result.error().message.c_str());
    return kExitUnreadable;  // the writer rolls back: nothing of this log is stored
  }
  if (!job.digest) {
    std::fprintf(stderr, "%s\n", job.digest.error().message.c_str());
    return kExitUnreadable;
  }
  if (!analysed) writer->set_sha256(*job.digest);
  auto store_extras = [&](int64_t match_id) -> Status {
    if (auto s = analysis::store_referee_stats(db, match_id, job.extras.referee.finish()); !s) {
      return Error{f + ": referee statistics: " + s.error().message};
    }
    if (auto s = analysis::prune_referee_stats(db); !s) return Error{f + ": referee statistics: " + s.error().message};
    auto v = job.extras.velocity.store(db, match_id);
    if (!v) return Error{f + ": velocity tracking: " + v.error().message};
    for (const auto& note : v->notes) {
      job.problems.push_back(f + ": velocity tracking: " + note);
      std::fprintf(stderr, "%s\n", job.problems.back().c_str());
    }
    return Ok{};
  };
  if (job.samples) {
    if (Status st = job.samples->replay(*writer); !st) {
      std::fprintf(stderr, "%s: %s\n", f.c_str(), st.error().message.c_str());
      return std::nullopt;
    }
    job.samples.reset();
  }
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
  // Blocks of 1 MiB and more come from mmap and go back to the system when freed. glibc raises this threshold to
  // the size of the first such block freed, after which the velocity analysis's grids (several MB per robot)
  // stayed in the heap and fragmented it: peak RSS of a 30-minute match with telemetry 186 -> 161 MB; the same
  // time, also for logs without telemetry.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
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
  // A file that is not an empty or a kickscope database is refused before anything is written to it.
  auto db = analysis::MatchDatabase::open(db_path);
  if (!db) {
    std::fprintf(stderr, "%s\n", db.error().message.c_str());
    return database_failure(db_path, kExitFailure);
  }
  int rc = kExitOk;
  if (jobs == 1 || files.size() == 1) {
    // Streaming: tracked samples go to the database as they are taken (memory independent of the log length).
    for (const auto& f : files) {
      ImportJob job;
      job.path = f;
      const auto code = store_job(*db, job, &config);
      if (!code) return database_failure(db_path, kExitFailure);
      rc = std::max(rc, *code);
    }
    return rc;
  }
  // Parallel: up to `jobs` logs are analysed at once while the finished ones are stored in input order (SQLite
  // has one writer), so at most `jobs` + 1 analyses are held; their samples wait in temporary files.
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
      return database_failure(db_path, kExitFailure);
    }
    rc = std::max(rc, *code);
  }
  return rc;
}

}  // namespace kickscope::cli
