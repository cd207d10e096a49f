// Fuzz target: the SSL log container reader and the whole summary path (container + every decoder) on
// arbitrary bytes, plain or gzip. Contract checked: no crash, no hang, and every error names the input.
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>

#include "kickscope/importers/log_summary.h"
#include "kickscope/importers/ssl_log.h"

namespace {

void check_names_input(const std::string& message) {
  if (message.rfind("fuzz.log:", 0) != 0) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace kickscope::ssl_log;
  const std::span<const uint8_t> bytes(data, size);
  // A small record cap keeps the fuzzer's memory small and exercises the cap path.
  ReaderOptions options;
  options.max_record_size = 1 << 20;
  auto reader = LogReader::open_buffer("fuzz.log", bytes, options);
  if (!reader) {
    check_names_input(reader.error().message);
    return 0;
  }
  const LogSummary s = summarize_log(*reader);
  for (const auto& p : s.problems) check_names_input(p);
  if (s.end == ReadEnd::kNotYet) std::abort();
  if (!reader->compressed()) {
    // Index handling on the same bytes: either a valid index or a clean error.
    auto again = LogReader::open_buffer("fuzz.log", bytes, options);
    if (again && again->has_index_trailer()) {
      auto idx = again->read_index();
      if (!idx) check_names_input(idx.error().message);
      auto st = again->seek_to_time(0);
      if (!st) check_names_input(st.error().message);
    }
  }
  return 0;
}
