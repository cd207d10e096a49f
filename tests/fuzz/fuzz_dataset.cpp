// Fuzz target: the CSV dataset reader on one window of arbitrary ball, robot, referee and command files (the
// input is split at 0xff bytes into the four files of a RobôCIn-layout folder). Contract: no crash, no hang;
// every problem and error names the folder or one of its files.
#include <stdlib.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "kickscope/importers/csv_dataset.h"

namespace {

/// A folder for this process's files, made once and removed at exit (its name kept in a plain array: the
/// string is destroyed before the exit handler runs).
char g_folder[] = "/tmp/kickscope-fuzz-dataset-XXXXXX";

const std::string& folder() {
  static const std::string dir = [] {
    if (mkdtemp(g_folder) == nullptr) std::abort();
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(g_folder, ec);
    });
    return std::string(g_folder);
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static constexpr std::array<const char*, 4> kFiles{"kickEvent0_raw_ball.csv", "kickEvent0_raw_robots.csv",
                                                     "kickEvent0_referee.csv", "kickEvent0_commands.csv"};
  size_t at = 0;
  for (const char* name : kFiles) {
    size_t end = at;
    while (end < size && data[end] != 0xff) ++end;
    std::ofstream(folder() + "/" + name, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data + at), static_cast<std::streamsize>(end - at));
    at = std::min(end + 1, size);
  }
  auto spec = kickscope::csv::detect_preset(folder());
  if (!spec) std::abort();
  auto reader = kickscope::csv::DatasetReader::open(*spec);
  const std::string prefix = folder();
  if (!reader) {
    if (reader.error().message.rfind(prefix, 0) != 0) std::abort();
    return 0;
  }
  kickscope::csv::DatasetRecord r;
  size_t records = 0;
  while (reader->next(r)) {
    if (++records > 10 * size + 10) std::abort();  // more records than rows: a loop
  }
  for (const auto& p : reader->problems()) {
    if (p.rfind(prefix, 0) != 0) std::abort();
  }
  return 0;
}
