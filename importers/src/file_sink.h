// A file written on a thread of its own: the caller fills 1 MiB buffers that the thread writes out as they are
// or gzip-compressed with ISA-L's igzip deflate (levels 1-3, a standard gzip stream every reader reads, several
// times faster than zlib's level 1), so the caller goes on while a buffer is compressed and written.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "kickscope/core/result.h"

namespace kickscope::ssl_log {

class FileSink {
 public:
  /// Creates `path` (truncated). `gzip_level`: 0 writes the bytes as they are; 1..3 igzip's levels (more is 3).
  static Result<std::unique_ptr<FileSink>> create(const std::string& path, int gzip_level);
  struct Impl;
  explicit FileSink(std::unique_ptr<Impl> impl);  ///< (create() makes the Impl)
  ~FileSink();
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;

  /// Buffers the bytes; false after a failure of the file (then error() says what it was; a failure is seen
  /// one or two buffers after the bytes it concerns).
  bool write(const void* data, size_t n);
  /// Writes what is left (ending the gzip stream) and closes the file; false after a failure.
  bool finish();
  const std::string& error() const;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace kickscope::ssl_log
