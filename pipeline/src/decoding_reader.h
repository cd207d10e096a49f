// Reading a log on a thread of its own: records decoded into SI types in batches and handed to the analysis.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "kickscope/analyzer/match_analyzer.h"
#include "kickscope/core/telemetry.h"
#include "kickscope/core/world.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"

namespace kickscope::pipeline {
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

/// A hand-over of batches between two threads, holding at most `capacity` (nullptr ends the stream). Each side
/// is woken only for several batches at once, not for each one: every wake-up costs the waking thread a system
/// call and can preempt the other thread on its core. A waiting consumer is woken once `wake_at` batches are
/// there (or the stream ends); a producer that found the queue full, once the consumer has taken `wake_at`
/// batches out of it.
class BatchQueue {
 public:
  BatchQueue(size_t capacity, size_t wake_at) : capacity_(capacity), wake_at_(std::min(wake_at, capacity)) {}
  void push(std::unique_ptr<DecodedBatch> batch) {
    std::unique_lock lock(mutex_);
    if (items_.size() >= capacity_) {
      producer_waits_ = true;
      changed_.wait(lock, [&] { return items_.size() + wake_at_ <= capacity_; });
      producer_waits_ = false;
    }
    const bool last = batch == nullptr;
    items_.push_back(std::move(batch));
    const bool wake = consumer_waits_ && (last || items_.size() >= wake_at_);
    lock.unlock();
    if (wake) changed_.notify_all();
  }
  std::unique_ptr<DecodedBatch> pop() {
    std::unique_lock lock(mutex_);
    if (items_.empty()) {
      consumer_waits_ = true;
      changed_.wait(lock, [&] { return !items_.empty(); });
      consumer_waits_ = false;
    }
    auto batch = std::move(items_.front());
    items_.pop_front();
    const bool wake = producer_waits_ && items_.size() + wake_at_ <= capacity_;
    lock.unlock();
    if (wake) changed_.notify_all();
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
  bool producer_waits_ = false;
  bool consumer_waits_ = false;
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
    // A batch's slots are made once, in place: grown one by one, the vector moved every record it held at each
    // doubling and touched twice the memory (a record is 1.2 KB).
    if (batch.records.capacity() < kBatchRecords) batch.records.reserve(kBatchRecords);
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

}  // namespace kickscope::pipeline
