// FileSink (see file_sink.h): buffers of 1 MiB handed to a writing (and compressing) thread through a queue of two.
#include "file_sink.h"

#include <fcntl.h>
#include <isa-l/igzip_lib.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace kickscope::ssl_log {

namespace {

constexpr size_t kSinkBufferBytes = size_t{1} << 20;
constexpr size_t kSinkQueued = 2;  ///< full buffers waiting for the thread, at most

/// A file descriptor closed on destruction.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() { close(); }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  bool close() {
    const int fd = fd_;
    fd_ = -1;
    return fd < 0 || ::close(fd) == 0;
  }

 private:
  int fd_;
};

/// Writes all n bytes (the kernel may take fewer per call); false with errno set on a failure.
bool write_all(int fd, const uint8_t* data, size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, data, n);
    if (k < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += k;
    n -= static_cast<size_t>(k);
  }
  return true;
}

/// igzip's state of one gzip stream at a level of 1..3, with the working memory that level needs.
struct IgzipStream {
  explicit IgzipStream(int level)
      : level_buf(level == 1   ? ISAL_DEF_LVL1_DEFAULT
                  : level == 2 ? ISAL_DEF_LVL2_DEFAULT
                               : ISAL_DEF_LVL3_DEFAULT) {
    isal_deflate_init(&z);
    z.gzip_flag = IGZIP_GZIP;
    z.level = static_cast<uint32_t>(level);
    z.level_buf = level_buf.data();
    z.level_buf_size = static_cast<uint32_t>(level_buf.size());
  }
  isal_zstream z;
  std::vector<uint8_t> level_buf;
};

}  // namespace

struct FileSink::Impl {
  explicit Impl(int fd) : file(fd) {}
  Fd file;
  int level = 0;
  std::vector<uint8_t> filling;  // the caller's buffer
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::vector<uint8_t>> full;  // for the thread, in order
  std::vector<std::vector<uint8_t>> spare;
  bool ending = false;
  bool failed = false;  // set by the thread; read under the mutex
  std::string error;
  std::thread thread;

  void run() {
    std::optional<IgzipStream> gzip;
    std::vector<uint8_t> out;
    if (level > 0) {
      gzip.emplace(level);
      out.resize(kSinkBufferBytes);
    }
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
      if (gzip) {
        isal_zstream& z = gzip->z;
        z.next_in = in.data();
        z.avail_in = static_cast<uint32_t>(in.size());
        z.end_of_stream = last ? 1 : 0;
        z.flush = NO_FLUSH;
        do {
          z.next_out = out.data();
          z.avail_out = static_cast<uint32_t>(out.size());
          if (isal_deflate(&z) != COMP_OK) return fail("compression failed");
          if (!write_all(file.get(), out.data(), out.size() - z.avail_out)) return fail(std::strerror(errno));
        } while (z.avail_in > 0 || (last && z.internal_state.state != ZSTATE_END));
      } else if (!write_all(file.get(), in.data(), in.size())) {
        return fail(std::strerror(errno));
      }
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

  /// Hands the caller's buffer to the thread (waits while kSinkQueued are waiting).
  bool hand_over() {
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return full.size() < kSinkQueued || failed; });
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
    filling.reserve(kSinkBufferBytes);
    return true;
  }
};

FileSink::FileSink(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

FileSink::~FileSink() {
  if (impl_->thread.joinable()) {
    {
      std::lock_guard lock(impl_->mutex);
      impl_->ending = true;
    }
    impl_->changed.notify_all();
    impl_->thread.join();
  }
}

Result<std::unique_ptr<FileSink>> FileSink::create(const std::string& path, int gzip_level) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) return Error{std::strerror(errno)};
  auto impl = std::make_unique<Impl>(fd);
  impl->level = gzip_level <= 0 ? 0 : std::min(gzip_level, 3);
  impl->filling.reserve(kSinkBufferBytes);
  Impl* p = impl.get();
  impl->thread = std::thread([p] { p->run(); });
  return std::make_unique<FileSink>(std::move(impl));
}

bool FileSink::write(const void* data, size_t n) {
  Impl& m = *impl_;
  const auto* bytes = static_cast<const uint8_t*>(data);
  while (n > 0) {
    const size_t take = std::min(n, kSinkBufferBytes - m.filling.size());
    m.filling.insert(m.filling.end(), bytes, bytes + take);
    bytes += take;
    n -= take;
    if (m.filling.size() == kSinkBufferBytes && !m.hand_over()) return false;
  }
  return true;
}

bool FileSink::finish() {
  Impl& m = *impl_;
  if (!m.filling.empty() && !m.hand_over()) {
    // the thread failed; fall through to join it
  }
  {
    std::lock_guard lock(m.mutex);
    m.ending = true;
  }
  m.changed.notify_all();
  m.thread.join();
  std::lock_guard lock(m.mutex);
  if (m.failed) return false;
  const bool closed = m.file.close();
  if (!closed) m.error = std::strerror(errno);
  return closed;
}

const std::string& FileSink::error() const {
  return impl_->error;
}

}  // namespace kickscope::ssl_log
