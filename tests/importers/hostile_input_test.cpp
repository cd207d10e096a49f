// Hostile sizes (issue 8): a gzip bomb, a million unknown records, a record claiming 2 GB. Reading stays in
// bounded memory and time and ends with a clean result.
#include <gtest/gtest.h>
#include <zlib.h>

#include <fstream>
#include <string>

#include "kickscope/importers/log_summary.h"
#include "kickscope/importers/ssl_log.h"
#include "support/temp_dir.h"

namespace kickscope::ssl_log {
namespace {

using kickscope::testing::TempDir;

// Peak resident memory of this process so far, in MiB (VmHWM).
double peak_rss_mib() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      double kib = 0;
      in >> kib;
      return kib / 1024.0;
    }
    in.ignore(1 << 12, '\n');
  }
  return 0.0;
}

TEST(hostile_input_test, gzip_bomb_reads_in_bounded_memory) {
  TempDir dir;
  const std::string path = dir.file("bomb.log.gz");
  // A valid header, then 128 MiB of zero bytes: 8 Mi blank records (time 0, type 0, size 0), ~130 KiB gzipped.
  gzFile g = gzopen(path.c_str(), "wb9");
  ASSERT_NE(g, nullptr);
  const std::string header = std::string("SSL_LOG_FILE") + std::string("\0\0\0\1", 4);
  gzwrite(g, header.data(), static_cast<unsigned>(header.size()));
  const std::string zeros(1 << 20, '\0');
  for (int i = 0; i < 128; ++i) gzwrite(g, zeros.data(), static_cast<unsigned>(zeros.size()));
  gzclose(g);
  const double before = peak_rss_mib();
  auto s = summarize_log(path);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->end, ReadEnd::kEndOfFile);
  EXPECT_EQ(s->records_per_type.at(kBlank), (uint64_t{128} << 20) / 16);
  EXPECT_EQ(s->log_bytes, 16 + (uint64_t{128} << 20));
  EXPECT_LT(peak_rss_mib(), before + 64.0);
}

TEST(hostile_input_test, a_million_unknown_records_are_skipped_and_counted) {
  TempDir dir;
  const std::string path = dir.file("unknown.log");
  {
    auto w = LogWriter::create(path);
    ASSERT_TRUE(w);
    for (int i = 0; i < 1'000'000; ++i) ASSERT_TRUE(w->write(i, 1002 + (i % 2), std::string_view()));
    ASSERT_TRUE(w->finish());
  }
  auto s = summarize_log(path);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->clean());
  EXPECT_EQ(s->unknown_type_records, 1'000'000u);
  EXPECT_EQ(s->records_per_type.at(1002), 500'000u);
}

TEST(hostile_input_test, a_record_claiming_2_gb_is_refused_without_allocating) {
  TempDir dir;
  const std::string path = dir.file("huge.log");
  std::string bytes = std::string("SSL_LOG_FILE") + std::string("\0\0\0\1", 4);
  bytes += std::string(8, '\0') + std::string("\0\0\0\4", 4) + std::string("\x7f\xff\xff\xff", 4);
  bytes += std::string(1000, 'x');
  std::ofstream(path, std::ios::binary) << bytes;
  const double before = peak_rss_mib();
  ReaderOptions big_cap;
  big_cap.max_record_size = INT32_MAX;  // even with the cap lifted, nothing is allocated up front
  auto r = LogReader::open(path, big_cap);
  ASSERT_TRUE(r);
  Record rec;
  EXPECT_FALSE(r->next(rec));
  EXPECT_EQ(r->end(), ReadEnd::kTruncated);
  EXPECT_EQ(r->error()->message, path + ":16: truncated record: payload has 1000 of 2147483647 bytes");
  EXPECT_LT(peak_rss_mib(), before + 16.0);
}

}  // namespace
}  // namespace kickscope::ssl_log
