// The SSL match's log output on a thread of its own: the simulating thread hands over records as core values
// (camera frames, referee packets, telemetry, tracker frames), and the thread encodes them, orders them by
// receiver time and writes them. Internal to sim/.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "kickscope/core/referee.h"
#include "kickscope/core/result.h"
#include "kickscope/core/telemetry.h"
#include "kickscope/core/world.h"
#include "kickscope/importers/ssl_log.h"

namespace kickscope::sim::detail {

/// A payload the thread makes before encoding it, from inputs fixed when it was pushed (a simulated camera frame
/// with its noise): the thread calls these in push order.
using MakeVision = std::function<VisionPacket()>;
using MakeTracked = std::function<TrackedFrame()>;

/// A record's payload: already encoded, or the value that the thread encodes (VisionPacket with the current
/// layout through a reused encoder, as the telemetry), or makes and encodes.
using RecordPayload = std::variant<std::string, VisionPacket, RefereeMessage, std::vector<RobotTelemetry>, TrackedFrame,
                                   MakeVision, MakeTracked>;

/// Writes what it is handed, in the order a RecordQueue that received the same push and flush_until calls on
/// the caller's thread would write it (so the file is the same byte for byte).
class RecordThread {
 public:
  /// Starts the thread; `writer` must outlive this object and is used only by the thread until finish().
  explicit RecordThread(ssl_log::LogWriter& writer);
  ~RecordThread();  ///< joins the thread (what was not flushed is dropped)
  RecordThread(const RecordThread&) = delete;
  RecordThread& operator=(const RecordThread&) = delete;

  /// Queues a record received at `ns` (records with the same time keep the order they were pushed in).
  void push(int64_t ns, int32_t type, RecordPayload payload);
  /// Writes every record received at or before `ns`; returns the first error the thread met so far (a failure
  /// is reported some calls after the record it concerns).
  Status flush_until(int64_t ns);
  /// Writes everything still queued and stops the thread; the writer is then the caller's again (to finish).
  Status finish();

 private:
  struct Job {
    int64_t ns;
    int32_t type;  ///< kFlush: write what was received at or before ns
    RecordPayload payload;
  };
  static constexpr int32_t kFlush = -1;
  void hand_over(bool last);
  void run();

  ssl_log::LogWriter& writer_;
  std::vector<Job> filling_;  // the caller's batch
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::vector<Job>> full_;    // batches for the thread, in order
  std::vector<std::vector<Job>> spare_;  // emptied batches, for their storage
  bool ending_ = false;
  bool discard_ = false;             // destroyed unfinished: the thread writes nothing more
  bool stopped_ = false;             // the thread has returned
  std::optional<Error> error_;       // the thread's first failure
  std::atomic<bool> failed_{false};  // error_ is set
  std::thread thread_;
};

}  // namespace kickscope::sim::detail
