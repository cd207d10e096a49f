// A temporary file written and read by offset (see temp_file.h).
#include "kickscope/analyzer/temp_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace kickscope::analysis {

namespace {

std::string reason(const char* what, ssize_t done) {
  return done < 0 ? std::strerror(errno) : std::string("short ") + what;
}

}  // namespace

Result<TempFile> TempFile::create() {
  std::FILE* f = std::tmpfile();
  if (f == nullptr) return Error{std::string("no temporary file: ") + std::strerror(errno)};
  return TempFile(f);
}

Status TempFile::write(uint64_t offset, std::span<const std::byte> bytes) {
  const ssize_t done = ::pwrite(::fileno(file_.get()), bytes.data(), bytes.size(), static_cast<off_t>(offset));
  if (done != static_cast<ssize_t>(bytes.size())) {
    return Error{"cannot write the temporary file: " + reason("write", done)};
  }
  return Ok{};
}

Status TempFile::read(uint64_t offset, std::span<std::byte> bytes) const {
  const ssize_t done = ::pread(::fileno(file_.get()), bytes.data(), bytes.size(), static_cast<off_t>(offset));
  if (done != static_cast<ssize_t>(bytes.size())) {
    return Error{"cannot read the temporary file: " + reason("read", done)};
  }
  return Ok{};
}

}  // namespace kickscope::analysis
