// GzipSink (see gzip_sink.h): buffers of 1 MiB handed to a compressing thread through a queue of two.
#include "gzip_sink.h"

#include <isa-l/igzip_lib.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

namespace kickscope::ssl_log {

namespace {

constexpr size_t kBufferBytes = size_t{1} << 20;
constexpr size_t kQueued = 2;  ///< full buffers waiting for the compressor, at most

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

struct GzipSink::Impl {
  std::unique_ptr<std::FILE, FileCloser> file;
  int level = 1;
  std::vector<uint8_t> filling;  // the writer's buffer
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::vector<uint8_t>> full;  // for the compressor, in order
  std::vector<std::vector<uint8_t>> spare;
  bool ending = false;
  bool failed = false;  // set by the compressor; read under the mutex
  std::string error;
  std::thread compressor;

  void run() {
    isal_zstream z;
    isal_deflate_init(&z);
    z.gzip_flag = IGZIP_GZIP;
    z.level = static_cast<uint32_t>(level);
    std::vector<uint8_t> level_buf(level == 1   ? ISAL_DEF_LVL1_DEFAULT
                                   : level == 2 ? ISAL_DEF_LVL2_DEFAULT
                                                : ISAL_DEF_LVL3_DEFAULT);
    z.level_buf = level_buf.data();
    z.level_buf_size = static_cast<uint32_t>(level_buf.size());
    std::vector<uint8_t> out(kBufferBytes);
    for (;;) {
      std::vector<uint8_t> in;
      bool last = false;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return !full.empty() || ending; });
        if (!full.empty()) {
          in = std::move(full.front());
          full.pop_front();
        }
        last = ending && full.empty();
      }
      changed.notify_all();
      z.next_in = in.data();
      z.avail_in = static_cast<uint32_t>(in.size());
      z.end_of_stream = last ? 1 : 0;
      z.flush = NO_FLUSH;
      do {
        z.next_out = out.data();
        z.avail_out = static_cast<uint32_t>(out.size());
        if (isal_deflate(&z) != COMP_OK) return fail("compression failed");
        const size_t n = out.size() - z.avail_out;
        if (n > 0 && std::fwrite(out.data(), 1, n, file.get()) != n) return fail(std::strerror(errno));
      } while (z.avail_in > 0 || (last && z.internal_state.state != ZSTATE_END));
      {
        std::lock_guard lock(mutex);
        in.clear();
        spare.push_back(std::move(in));
      }
      changed.notify_all();
      if (last) return;
    }
  }

  void fail(const std::string& what) {
    std::lock_guard lock(mutex);
    failed = true;
    error = what;
    full.clear();
    changed.notify_all();
  }

  /// Hands the writer's buffer to the compressor (waits while kQueued are waiting).
  bool hand_over() {
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return full.size() < kQueued || failed; });
    if (failed) return false;
    full.push_back(std::move(filling));
    if (!spare.empty()) {
      filling = std::move(spare.back());
      spare.pop_back();
    } else {
      filling = {};
    }
    lock.unlock();
    changed.notify_all();
    filling.reserve(kBufferBytes);
    return true;
  }
};

GzipSink::GzipSink(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

GzipSink::~GzipSink() {
  if (impl_->compressor.joinable()) {
    {
      std::lock_guard lock(impl_->mutex);
      impl_->ending = true;
    }
    impl_->changed.notify_all();
    impl_->compressor.join();
  }
}

Result<std::unique_ptr<GzipSink>> GzipSink::create(const std::string& path, int level) {
  auto impl = std::make_unique<Impl>();
  impl->file.reset(std::fopen(path.c_str(), "wb"));
  if (!impl->file) return Error{std::strerror(errno)};
  std::setvbuf(impl->file.get(), nullptr, _IOFBF, kBufferBytes);
  impl->level = std::clamp(level, 1, 3);
  impl->filling.reserve(kBufferBytes);
  Impl* p = impl.get();
  impl->compressor = std::thread([p] { p->run(); });
  return std::make_unique<GzipSink>(std::move(impl));
}

bool GzipSink::write(const void* data, size_t n) {
  Impl& m = *impl_;
  const auto* bytes = static_cast<const uint8_t*>(data);
  while (n > 0) {
    const size_t take = std::min(n, kBufferBytes - m.filling.size());
    m.filling.insert(m.filling.end(), bytes, bytes + take);
    bytes += take;
    n -= take;
    if (m.filling.size() == kBufferBytes && !m.hand_over()) return false;
  }
  return true;
}

bool GzipSink::finish() {
  Impl& m = *impl_;
  if (!m.filling.empty() && !m.hand_over()) {
    // the compressor failed; fall through to join it
  }
  {
    std::lock_guard lock(m.mutex);
    m.ending = true;
  }
  m.changed.notify_all();
  m.compressor.join();
  std::lock_guard lock(m.mutex);
  if (m.failed) return false;
  const bool closed = std::fclose(m.file.release()) == 0;
  if (!closed) m.error = std::strerror(errno);
  return closed;
}

const std::string& GzipSink::error() const {
  return impl_->error;
}

}  // namespace kickscope::ssl_log
