// RecordThread (see record_thread.h): batches of records and flush points handed over through a queue of four.
#include "record_thread.h"

#include <algorithm>
#include <limits>
#include <utility>

#include "kickscope/importers/ssl_messages.h"
#include "log_output.h"

namespace kickscope::sim::detail {

namespace {

constexpr size_t kBatchJobs = 256;  ///< records and flush points per hand-over (half a simulated second or so)
constexpr size_t kBatchesQueued = 4;

}  // namespace

RecordThread::RecordThread(ssl_log::LogWriter& writer) : writer_(writer) {
  filling_.reserve(kBatchJobs + 1);
  thread_ = std::thread([this] { run(); });
}

RecordThread::~RecordThread() {
  if (thread_.joinable()) {
    {
      std::lock_guard lock(mutex_);
      ending_ = true;
      discard_ = true;
      full_.clear();
    }
    changed_.notify_all();
    thread_.join();
  }
}

void RecordThread::push(int64_t ns, int32_t type, RecordPayload payload) {
  filling_.push_back(Job{ns, type, std::move(payload)});
}

Status RecordThread::flush_until(int64_t ns) {
  if (!filling_.empty() && filling_.back().type == kFlush) {
    filling_.back().ns = std::max(filling_.back().ns, ns);  // nothing pushed since the last flush: one is enough
  } else {
    filling_.push_back(Job{ns, kFlush, std::string()});
  }
  if (filling_.size() >= kBatchJobs) hand_over(false);
  if (failed_.load(std::memory_order_acquire)) {
    std::lock_guard lock(mutex_);
    return *error_;
  }
  return Ok{};
}

Status RecordThread::finish() {
  hand_over(true);
  thread_.join();
  if (error_) return *error_;
  return Ok{};
}

void RecordThread::hand_over(bool last) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return full_.size() < kBatchesQueued || stopped_; });
  if (!stopped_) full_.push_back(std::move(filling_));
  ending_ = last;
  std::vector<Job> reused;
  if (!spare_.empty()) {
    reused = std::move(spare_.back());
    spare_.pop_back();
  }
  lock.unlock();
  changed_.notify_all();
  // The payloads are destroyed here, on the thread that allocated them: freed on the other thread, their memory
  // went to that thread's cache, and every new frame and telemetry vector took fresh pages.
  reused.clear();
  if (reused.capacity() == 0) reused.reserve(kBatchJobs + 1);
  filling_ = std::move(reused);
}

void RecordThread::run() {
  RecordQueue queue;
  ssl_log::MessageEncoder encoder;
  auto encode = [&](RecordPayload& p) -> std::string {
    struct Encode {
      ssl_log::MessageEncoder& encoder;
      std::string operator()(std::string& s) const { return std::move(s); }
      std::string operator()(const VisionPacket& v) const { return encoder.vision(v); }
      std::string operator()(const RefereeMessage& r) const { return ssl_log::encode_referee(r); }
      std::string operator()(const std::vector<RobotTelemetry>& t) const { return encoder.telemetry(t); }
      std::string operator()(const TrackedFrame& f) const { return ssl_log::encode_tracker(f); }
      std::string operator()(const MakeVision& make) const { return encoder.vision(make()); }
      std::string operator()(const MakeTracked& make) const { return ssl_log::encode_tracker(make()); }
    };
    return std::visit(Encode{encoder}, p);
  };
  for (;;) {
    std::vector<Job> batch;
    bool last = false;
    bool discard = false;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return !full_.empty() || ending_; });
      if (!full_.empty()) {
        batch = std::move(full_.front());
        full_.pop_front();
      }
      last = ending_ && full_.empty();
      discard = discard_;
    }
    changed_.notify_all();
    if (discard) return;
    for (Job& job : batch) {
      if (job.type != kFlush) {
        queue.push(job.ns, job.type, encode(job.payload));
        continue;
      }
      if (Status s = queue.flush_until(job.ns, writer_); !s.ok()) {
        std::lock_guard lock(mutex_);
        error_ = s.error();
        failed_.store(true, std::memory_order_release);
        stopped_ = true;
        full_.clear();
        changed_.notify_all();
        return;
      }
    }
    if (last) {
      // The end: everything still queued, as the caller's final flush_until(INT64_MAX) would.
      Status s = queue.flush_until(std::numeric_limits<int64_t>::max(), writer_);
      std::lock_guard lock(mutex_);
      if (!s.ok()) {
        error_ = s.error();
        failed_.store(true, std::memory_order_release);
      }
      stopped_ = true;
      changed_.notify_all();
      return;
    }
    std::lock_guard lock(mutex_);
    spare_.push_back(std::move(batch));  // with its payloads, which the caller's thread destroys
  }
}

}  // namespace kickscope::sim::detail
