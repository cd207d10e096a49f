// A temporary file written and read by offset (see temp_file.h).
#include "kickscope/analyzer/temp_file.h"

#include <unistd.h>

#include <stdlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

namespace kickscope::analysis {

namespace {

std::string reason(const char* what, ssize_t done) {
  return done < 0 ? std::strerror(errno) : std::string("short ") + what;
}

}  // namespace

std::FILE* open_temporary(std::string& error) {
  std::error_code ec;
  std::filesystem::path dir = std::filesystem::temp_directory_path(ec);  // $TMPDIR, else /tmp
  if (ec) dir = "/tmp";
  std::string name = (dir / "kickscope-XXXXXX").string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    error = "no temporary file in " + dir.string() + ": " + std::strerror(errno);
    return nullptr;
  }
  ::unlink(name.c_str());
  std::FILE* f = ::fdopen(fd, "w+b");
  if (f == nullptr) {
    error = "no temporary file in " + dir.string() + ": " + std::strerror(errno);
    ::close(fd);
  }
  return f;
}

Result<TempFile> TempFile::create() {
  std::string error;
  std::FILE* f = open_temporary(error);
  if (f == nullptr) return Error{error};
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
