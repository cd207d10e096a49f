// Fuzz target: the CSV tracking importer on arbitrary ball and robot files (the input is split at its first
// 0xff byte into the two files, written to memory files). Contract: no crash, errors name the file and line.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "kickscope/importers/csv_tracking.h"

namespace {

// An anonymous in-memory file, readable by path through /proc/self/fd.
struct MemFile {
  int fd = -1;
  std::string path;
  MemFile(const uint8_t* data, size_t n) {
    fd = memfd_create("fuzz.csv", 0);
    if (fd < 0) std::abort();
    size_t done = 0;
    while (done < n) {
      const ssize_t w = write(fd, data + done, n - done);
      if (w <= 0) std::abort();
      done += static_cast<size_t>(w);
    }
    path = "/proc/self/fd/" + std::to_string(fd);
  }
  ~MemFile() { close(fd); }
  MemFile(const MemFile&) = delete;
  MemFile& operator=(const MemFile&) = delete;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  size_t split = 0;
  while (split < size && data[split] != 0xff) ++split;
  MemFile ball(data, split);
  MemFile robots(data + std::min(split + 1, size), size - std::min(split + 1, size));
  auto r = kickscope::csv::read_tracking_csv(ball.path, robots.path);
  if (!r) {
    const std::string& m = r.error().message;
    if (m.rfind(ball.path + ":", 0) != 0 && m.rfind(robots.path + ":", 0) != 0) std::abort();
  }
  return 0;
}
