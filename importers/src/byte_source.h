// Sequential byte sources under the log reader: a plain file, and a gzip stream decompressed with zlib.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "kickscope/core/result.h"
#include "kickscope/importers/ssl_log.h"

namespace kickscope::ssl_log {

/// A fault that ended a source: its kind and the complete "path:offset: what" message.
struct SourceFault {
  ReadEnd kind = ReadEnd::kIoError;
  std::string message;
};

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  /// Reads up to n bytes into dst; returns the count, 0 at the end of the data or after a fault (see fault()).
  virtual size_t read(uint8_t* dst, size_t n) = 0;
  /// The next bytes without a copy where the source has them in memory (a background thread's buffer, a
  /// memory source); valid until the next call of next_chunk() or read(). Empty at the end of the data or after
  /// a fault. The default reads into a buffer of the source's own. A reader uses either this or read().
  virtual std::span<const uint8_t> next_chunk();
  /// Bytes of the underlying file consumed so far.
  virtual uint64_t file_offset() const = 0;
  const std::optional<SourceFault>& fault() const { return fault_; }

  /// Random access for plain files only; false for compressed sources.
  virtual bool seekable() const { return false; }
  virtual Status seek(uint64_t /*offset*/) { return Error{"seek is not possible in a compressed stream"}; }
  /// Reads exactly n bytes at `offset` without moving the stream (plain files only).
  virtual Status pread_exact(uint64_t /*offset*/, void* /*dst*/, size_t /*n*/) {
    return Error{"random access is not possible in a compressed stream"};
  }

 protected:
  std::optional<SourceFault> fault_;

 private:
  std::vector<uint8_t> chunk_;
};

/// A file descriptor owned by RAII.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  UniqueFd(UniqueFd&& o) noexcept : fd_(o.release()) {}
  UniqueFd& operator=(UniqueFd&& o) noexcept;
  ~UniqueFd();
  int get() const { return fd_; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_ = -1;
};

/// Opens `path` for reading; the size is returned through `size`.
Result<UniqueFd> open_for_reading(const std::string& path, uint64_t& size);

std::unique_ptr<ByteSource> make_file_source(const std::string& path, UniqueFd fd);
/// A source over bytes in memory (not owned).
std::unique_ptr<ByteSource> make_memory_source(std::span<const uint8_t> data);
/// Runs `inner` (a decompressor, or a plain file) on a background thread that fills a bounded queue of buffers
/// (`buffers` + 2 of `buffer_size` bytes, in one mapping rounded up to 2 MiB, in huge pages where the kernel
/// gives them); read() and next_chunk() consume them. Faults arrive after the data read before them. Not
/// seekable. `on_bytes`, if set, sees every buffer on the background thread, in order, before it is queued; it
/// must not throw. Buffers are reused; each is touched once (page faults cost more than the extra hand-overs of
/// smaller buffers: 16 x 256 KiB took 6 % less CPU than 4 x 4 MiB for an import of a .log.gz).
std::unique_ptr<ByteSource> make_threaded_source(std::unique_ptr<ByteSource> inner, size_t buffers = 16,
                                                 size_t buffer_size = size_t{256} << 10,
                                                 std::function<void(std::span<const uint8_t>)> on_bytes = {});
std::unique_ptr<ByteSource> make_gzip_source(const std::string& path, std::unique_ptr<ByteSource> file,
                                             Inflater inflater);

}  // namespace kickscope::ssl_log
