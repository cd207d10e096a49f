// gzip output compressed on a thread of its own with ISA-L's igzip deflate (levels 1-3, a standard gzip stream
// every reader reads, several times faster than zlib's level 1), so the writer goes on while a buffer is
// compressed.
#pragma once

#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>

#include "kickscope/core/result.h"

namespace kickscope::ssl_log {

class GzipSink {
 public:
  /// Creates `path` (truncated). `level`: igzip's 1..3 (clamped).
  static Result<std::unique_ptr<GzipSink>> create(const std::string& path, int level);
  struct Impl;
  explicit GzipSink(std::unique_ptr<Impl> impl);  ///< (create() makes the Impl)
  ~GzipSink();
  GzipSink(const GzipSink&) = delete;
  GzipSink& operator=(const GzipSink&) = delete;

  /// Buffers the bytes; false after a failure of the file (then error() says what it was).
  bool write(const void* data, size_t n);
  /// Compresses what is left, ends the stream and closes the file; false after a failure.
  bool finish();
  const std::string& error() const;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace kickscope::ssl_log
