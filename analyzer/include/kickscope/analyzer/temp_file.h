// A temporary file written and read by byte offset (several threads may read it at once); it is gone when closed.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <string>

#include "kickscope/core/result.h"

namespace kickscope::analysis {

/// An unnamed temporary file (unlinked at once) in the temporary folder: $TMPDIR, else /tmp (so a user whose /tmp
/// is small points TMPDIR elsewhere); nullptr with `error` set ("no temporary file in DIR: reason") when there is
/// none. The caller owns the FILE.
std::FILE* open_temporary(std::string& error);

class TempFile {
 public:
  /// A new, empty file; the error says why there is none.
  static Result<TempFile> create();

  /// All of `bytes` at `offset`; the error says what went wrong (the system's reason, or a short transfer).
  Status write(uint64_t offset, std::span<const std::byte> bytes);
  Status read(uint64_t offset, std::span<std::byte> bytes) const;

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  explicit TempFile(std::FILE* f) : file_(f) {}
  std::unique_ptr<std::FILE, Closer> file_;
};

}  // namespace kickscope::analysis
