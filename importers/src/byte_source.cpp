// Plain-file and gzip byte sources for the log reader (see byte_source.h).
#include "byte_source.h"

#include <fcntl.h>
#include <isa-l/igzip_lib.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>
#include <new>
#include <thread>
#include <utility>
#include <vector>

#include "kickscope/platform/huge_pages.h"

namespace kickscope::ssl_log {

UniqueFd& UniqueFd::operator=(UniqueFd&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.release();
  }
  return *this;
}

UniqueFd::~UniqueFd() {
  if (fd_ >= 0) ::close(fd_);
}

Result<UniqueFd> open_for_reading(const std::string& path, uint64_t& size) {
  UniqueFd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) return Error{path + ": cannot open: " + std::strerror(errno)};
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) return Error{path + ": cannot stat: " + std::strerror(errno)};
  if (S_ISDIR(st.st_mode)) return Error{path + ": is a directory"};
  size = S_ISREG(st.st_mode) ? static_cast<uint64_t>(st.st_size) : 0;
  return fd;
}

std::span<const uint8_t> ByteSource::next_chunk() {
  constexpr size_t kChunkBytes = size_t{1} << 20;
  if (chunk_.size() != kChunkBytes) chunk_.resize(kChunkBytes);
  const size_t got = read(chunk_.data(), chunk_.size());
  return {chunk_.data(), got};
}

namespace {

class FileSource final : public ByteSource {
 public:
  FileSource(std::string path, UniqueFd fd) : path_(std::move(path)), fd_(std::move(fd)) {
    struct stat st {};
    seekable_ = ::fstat(fd_.get(), &st) == 0 && S_ISREG(st.st_mode);
  }

  size_t read(uint8_t* dst, size_t n) override {
    if (fault_) return 0;
    for (;;) {
      const ssize_t r = ::read(fd_.get(), dst, n);
      if (r >= 0) {
        offset_ += static_cast<uint64_t>(r);
        return static_cast<size_t>(r);
      }
      if (errno == EINTR) continue;
      fault_ = SourceFault{ReadEnd::kIoError,
                           path_ + ":" + std::to_string(offset_) + ": read failed: " + std::strerror(errno)};
      return 0;
    }
  }

  uint64_t file_offset() const override { return offset_; }
  bool seekable() const override { return seekable_; }

  Status seek(uint64_t offset) override {
    if (::lseek(fd_.get(), static_cast<off_t>(offset), SEEK_SET) < 0) {
      return Error{path_ + ":" + std::to_string(offset) + ": seek failed: " + std::strerror(errno)};
    }
    offset_ = offset;
    fault_.reset();
    return Ok{};
  }

  Status pread_exact(uint64_t offset, void* dst, size_t n) override {
    auto* p = static_cast<uint8_t*>(dst);
    size_t done = 0;
    while (done < n) {
      const ssize_t r = ::pread(fd_.get(), p + done, n - done, static_cast<off_t>(offset + done));
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) return Error{path_ + ":" + std::to_string(offset) + ": read failed: " + std::strerror(errno)};
      if (r == 0) return Error{path_ + ":" + std::to_string(offset + done) + ": unexpected end of file"};
      done += static_cast<size_t>(r);
    }
    return Ok{};
  }

 private:
  std::string path_;
  UniqueFd fd_;
  uint64_t offset_ = 0;
  bool seekable_ = false;
};

class MemorySource final : public ByteSource {
 public:
  explicit MemorySource(std::span<const uint8_t> data) : data_(data) {}
  size_t read(uint8_t* dst, size_t n) override {
    const size_t k = std::min(n, data_.size() - static_cast<size_t>(pos_));
    if (k > 0) std::memcpy(dst, data_.data() + pos_, k);
    pos_ += k;
    return k;
  }
  std::span<const uint8_t> next_chunk() override {
    const auto start = static_cast<size_t>(pos_);
    pos_ = data_.size();
    return data_.subspan(start);
  }
  uint64_t file_offset() const override { return pos_; }
  bool seekable() const override { return true; }
  Status seek(uint64_t offset) override {
    if (offset > data_.size()) return Error{"seek past the end"};
    pos_ = offset;
    return Ok{};
  }
  Status pread_exact(uint64_t offset, void* dst, size_t n) override {
    if (offset > data_.size() || n > data_.size() - offset) return Error{"read past the end"};
    std::memcpy(dst, data_.data() + offset, n);
    return Ok{};
  }

 private:
  std::span<const uint8_t> data_;
  uint64_t pos_ = 0;
};

// gzip via zlib's inflate (windowBits 15 + 16: gzip wrapper with CRC-32 and length check). Concatenated
// members are read as one stream, as gzip(1) does.
class GzipSource final : public ByteSource {
 public:
  GzipSource(std::string path, std::unique_ptr<ByteSource> file)
      : path_(std::move(path)), file_(std::move(file)), in_(kInputChunk) {
    zs_.zalloc = Z_NULL;
    zs_.zfree = Z_NULL;
    zs_.opaque = Z_NULL;
    if (inflateInit2(&zs_, 15 + 16) != Z_OK) throw std::runtime_error("zlib inflateInit2 failed");
  }
  ~GzipSource() override { inflateEnd(&zs_); }
  GzipSource(const GzipSource&) = delete;
  GzipSource& operator=(const GzipSource&) = delete;

  size_t read(uint8_t* dst, size_t n) override {
    if (fault_ || done_ || n == 0) return 0;
    zs_.next_out = dst;
    zs_.avail_out = static_cast<uInt>(std::min<size_t>(n, 1u << 30));
    const uInt want = zs_.avail_out;
    while (zs_.avail_out == want) {
      if (zs_.avail_in == 0) {
        if (!refill()) {
          if (fault_) break;
          // End of file inside a member (or before any member: the file was empty after the magic check).
          fault_ = SourceFault{ReadEnd::kTruncated, path_ + ":" + std::to_string(compressed_offset()) +
                                                        ": gzip stream is truncated (" +
                                                        std::to_string(total_out_ + (want - zs_.avail_out)) +
                                                        " bytes were decompressed before the end of the file)"};
          break;
        }
      }
      const int rc = inflate(&zs_, Z_NO_FLUSH);
      if (rc == Z_STREAM_END) {
        // Another member may follow; anything that is not a gzip member is corrupt trailing data.
        if (zs_.avail_in == 0 && !refill()) {
          if (!fault_) done_ = true;
          break;
        }
        if (zs_.avail_in >= 1 && zs_.next_in[0] != 0x1f) {
          fault_ = SourceFault{ReadEnd::kCorrupt, path_ + ":" + std::to_string(compressed_offset()) +
                                                      ": data after the end of the gzip stream is not gzip"};
          break;
        }
        inflateReset(&zs_);
        continue;
      }
      if (rc == Z_OK || rc == Z_BUF_ERROR) continue;
      const char* what = zs_.msg != nullptr ? zs_.msg : "inflate failed";
      fault_ = SourceFault{rc == Z_MEM_ERROR ? ReadEnd::kIoError : ReadEnd::kCorrupt,
                           path_ + ":" + std::to_string(compressed_offset()) + ": gzip data is corrupt (" + what + ")"};
      break;
    }
    const size_t got = want - zs_.avail_out;
    total_out_ += got;
    return got;
  }

  uint64_t file_offset() const override { return file_->file_offset(); }

 private:
  static constexpr size_t kInputChunk = size_t{1} << 18;

  uint64_t compressed_offset() const { return file_->file_offset() - zs_.avail_in; }

  bool refill() {
    const size_t got = file_->read(in_.data(), in_.size());
    if (got == 0) {
      if (file_->fault()) fault_ = file_->fault();
      return false;
    }
    zs_.next_in = in_.data();
    zs_.avail_in = static_cast<uInt>(got);
    return true;
  }

  std::string path_;
  std::unique_ptr<ByteSource> file_;
  std::vector<uint8_t> in_;
  z_stream zs_{};
  uint64_t total_out_ = 0;
  bool done_ = false;
};

// gzip via ISA-L's igzip inflate (several times faster than zlib on x86-64), with the same contract as
// GzipSource: CRC-32 and length checked, concatenated members read as one stream.
class IsalGzipSource final : public ByteSource {
 public:
  IsalGzipSource(std::string path, std::unique_ptr<ByteSource> file)
      : path_(std::move(path)), file_(std::move(file)), in_(kInputChunk), st_(std::make_unique<inflate_state>()) {
    isal_inflate_init(st_.get());
    st_->crc_flag = ISAL_GZIP;
  }

  size_t read(uint8_t* dst, size_t n) override {
    if (fault_ || done_ || n == 0) return 0;
    st_->next_out = dst;
    st_->avail_out = static_cast<uint32_t>(std::min<size_t>(n, 1u << 30));
    const uint32_t want = st_->avail_out;
    while (st_->avail_out == want) {
      if (st_->block_state == ISAL_BLOCK_FINISH) {
        // A member ended; another may follow, anything else is corrupt trailing data.
        if (st_->avail_in == 0 && !refill()) {
          if (!fault_) done_ = true;
          break;
        }
        if (st_->next_in[0] != 0x1f) {
          fault_ = SourceFault{ReadEnd::kCorrupt, path_ + ":" + std::to_string(compressed_offset()) +
                                                      ": data after the end of the gzip stream is not gzip"};
          break;
        }
        uint8_t* next_in = st_->next_in;
        const uint32_t avail_in = st_->avail_in;
        isal_inflate_reset(st_.get());
        st_->crc_flag = ISAL_GZIP;
        st_->next_in = next_in;
        st_->avail_in = avail_in;
        st_->next_out = dst + (want - st_->avail_out);
        continue;
      }
      const uint32_t in_before = st_->avail_in;
      const int rc = isal_inflate(st_.get());
      if (rc < 0 || rc == ISAL_NEED_DICT) {
        fault_ = SourceFault{ReadEnd::kCorrupt, path_ + ":" + std::to_string(compressed_offset()) +
                                                    ": gzip data is corrupt (" + describe(rc) + ")"};
        break;
      }
      if (st_->avail_out != want || st_->block_state == ISAL_BLOCK_FINISH) continue;
      if (st_->avail_in == 0) {
        if (!refill()) {
          if (fault_) break;
          fault_ = SourceFault{ReadEnd::kTruncated, path_ + ":" + std::to_string(compressed_offset()) +
                                                        ": gzip stream is truncated (" + std::to_string(total_out_) +
                                                        " bytes were decompressed before the end of the file)"};
          break;
        }
      } else if (st_->avail_in == in_before) {
        fault_ = SourceFault{ReadEnd::kCorrupt, path_ + ":" + std::to_string(compressed_offset()) +
                                                    ": gzip data is corrupt (no progress)"};
        break;
      }
    }
    const size_t got = want - st_->avail_out;
    total_out_ += got;
    return got;
  }

  uint64_t file_offset() const override { return file_->file_offset(); }

 private:
  static constexpr size_t kInputChunk = size_t{1} << 18;

  static std::string describe(int rc) {
    switch (rc) {
      case ISAL_INVALID_BLOCK:
        return "invalid block";
      case ISAL_INVALID_SYMBOL:
        return "invalid code";
      case ISAL_INVALID_LOOKBACK:
        return "invalid distance too far back";
      case ISAL_INVALID_WRAPPER:
        return "incorrect header check";
      case ISAL_UNSUPPORTED_METHOD:
        return "unknown compression method";
      case ISAL_INCORRECT_CHECKSUM:
        return "incorrect data check";
      case ISAL_NEED_DICT:
        return "needs a preset dictionary";
      default:
        return "inflate error " + std::to_string(rc);
    }
  }

  uint64_t compressed_offset() const { return file_->file_offset() - st_->avail_in; }

  bool refill() {
    const size_t got = file_->read(in_.data(), in_.size());
    if (got == 0) {
      if (file_->fault()) fault_ = file_->fault();
      return false;
    }
    st_->next_in = in_.data();
    st_->avail_in = static_cast<uint32_t>(got);
    return true;
  }

  std::string path_;
  std::unique_ptr<ByteSource> file_;
  std::vector<uint8_t> in_;
  std::unique_ptr<inflate_state> st_;  // large (tens of KiB): on the heap
  uint64_t total_out_ = 0;
  bool done_ = false;
};

// Producer/consumer over a bounded queue: the producer thread owns `inner_` until it stops.
class ThreadedSource final : public ByteSource {
  /// A slot's bytes in use.
  struct Buffer {
    uint8_t* data = nullptr;
    size_t size = 0;
  };

 public:
  ThreadedSource(std::unique_ptr<ByteSource> inner, size_t buffers, size_t buffer_size,
                 std::function<void(std::span<const uint8_t>)> on_bytes)
      : inner_(std::move(inner)),
        max_buffers_(std::max<size_t>(buffers, 2)),
        buffer_size_(buffer_size),
        on_bytes_(std::move(on_bytes)),
        slots_((max_buffers_ + 2) * buffer_size_) {
    // Queued, being read and being filled: at most max_buffers_ + 2 at once. In huge pages the first fill of a
    // plain log's 2 MiB of buffers costs one page fault, not 512.
    if (slots_.empty()) throw std::bad_alloc();
    for (size_t i = 0; i < max_buffers_ + 2; ++i) spare_.push_back(Buffer{slots_.data() + i * buffer_size_, 0});
    producer_ = std::thread([this] { produce(); });
  }
  ~ThreadedSource() override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    producer_.join();
  }
  ThreadedSource(const ThreadedSource&) = delete;
  ThreadedSource& operator=(const ThreadedSource&) = delete;

  size_t read(uint8_t* dst, size_t n) override {
    size_t done = 0;
    while (done < n) {
      if (current_pos_ == current_.size) {
        if (!next_buffer()) break;
      }
      const size_t k = std::min(n - done, current_.size - current_pos_);
      std::memcpy(dst + done, current_.data + current_pos_, k);
      current_pos_ += k;
      done += k;
    }
    return done;
  }

  std::span<const uint8_t> next_chunk() override {
    if (current_pos_ == current_.size && !next_buffer()) return {};
    const std::span<const uint8_t> rest(current_.data + current_pos_, current_.size - current_pos_);
    current_pos_ = current_.size;
    return rest;
  }

  uint64_t file_offset() const override { return file_offset_.load(std::memory_order_relaxed); }

 private:
  // Each side wakes the other only when it waits, and a producer that found the queue full only once half of
  // it is free again: a wake-up costs the waking thread a system call and can preempt the other thread.
  bool next_buffer() {
    std::unique_lock<std::mutex> lock(mu_);
    if (queue_.empty() && !finished_) {
      consumer_waits_ = true;
      cv_.wait(lock, [this] { return !queue_.empty() || finished_; });
      consumer_waits_ = false;
    }
    if (queue_.empty()) {
      if (inner_fault_) fault_ = inner_fault_;
      return false;
    }
    if (current_.data != nullptr) spare_.push_back(current_);
    current_ = queue_.front();
    queue_.pop_front();
    current_pos_ = 0;
    const bool wake = producer_waits_ && queue_.size() <= max_buffers_ / 2;
    lock.unlock();
    if (wake) cv_.notify_all();
    return true;
  }

  void produce() {
    for (;;) {
      Buffer buf;
      {
        std::unique_lock<std::mutex> lock(mu_);
        if (!stop_ && queue_.size() >= max_buffers_) {
          producer_waits_ = true;
          cv_.wait(lock, [this] { return stop_ || queue_.size() <= max_buffers_ / 2; });
          producer_waits_ = false;
        }
        if (stop_) return;
        buf = spare_.back();  // never empty here: see the constructor
        spare_.pop_back();
      }
      size_t filled = 0;
      while (filled < buffer_size_) {
        const size_t got = inner_->read(buf.data + filled, buffer_size_ - filled);
        if (got == 0) break;
        filled += got;
      }
      buf.size = filled;
      if (on_bytes_ && filled > 0) on_bytes_(std::span<const uint8_t>(buf.data, filled));
      file_offset_.store(inner_->file_offset(), std::memory_order_relaxed);
      std::unique_lock<std::mutex> lock(mu_);
      if (filled > 0) queue_.push_back(buf);
      const bool last = filled < buffer_size_;
      if (last) {
        inner_fault_ = inner_->fault();
        finished_ = true;
      }
      const bool wake = consumer_waits_;
      lock.unlock();
      if (wake) cv_.notify_all();
      if (last) return;
    }
  }

  std::unique_ptr<ByteSource> inner_;
  const size_t max_buffers_;
  const size_t buffer_size_;
  const std::function<void(std::span<const uint8_t>)> on_bytes_;
  HugePages slots_;  ///< the buffers' bytes
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Buffer> queue_;
  std::vector<Buffer> spare_;
  std::optional<SourceFault> inner_fault_;
  bool finished_ = false;
  bool stop_ = false;
  bool producer_waits_ = false;
  bool consumer_waits_ = false;
  std::atomic<uint64_t> file_offset_{0};
  Buffer current_;
  size_t current_pos_ = 0;
  std::thread producer_;
};

}  // namespace

std::unique_ptr<ByteSource> make_file_source(const std::string& path, UniqueFd fd) {
  return std::make_unique<FileSource>(path, std::move(fd));
}

std::unique_ptr<ByteSource> make_threaded_source(std::unique_ptr<ByteSource> inner, size_t buffers, size_t buffer_size,
                                                 std::function<void(std::span<const uint8_t>)> on_bytes) {
  return std::make_unique<ThreadedSource>(std::move(inner), buffers, buffer_size, std::move(on_bytes));
}

std::unique_ptr<ByteSource> make_memory_source(std::span<const uint8_t> data) {
  return std::make_unique<MemorySource>(data);
}

std::unique_ptr<ByteSource> make_gzip_source(const std::string& path, std::unique_ptr<ByteSource> file,
                                             Inflater inflater) {
  if (inflater == Inflater::kZlib) return std::make_unique<GzipSource>(path, std::move(file));
  return std::make_unique<IsalGzipSource>(path, std::move(file));
}

}  // namespace kickscope::ssl_log
