// Hostile sizes: a gzip bomb, a million unknown records, a record claiming 2 GB. Reading stays in
// bounded memory and time and ends with a clean result.
#include <gtest/gtest.h>
#include <zlib.h>

#include <fstream>
#include <string>

#include "kickscope/importers/csv_tracking.h"
#include "kickscope/importers/log_summary.h"
#include "kickscope/importers/ssl_log.h"
#include "support/temp_dir.h"

namespace kickscope::ssl_log {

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

namespace {

using kickscope::testing::TempDir;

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

namespace kickscope::csv {
namespace {

TEST(hostile_input_test, a_100_mb_csv_line_is_refused_in_bounded_memory) {
  kickscope::testing::TempDir dir;
  const std::string path = dir.file("ball.csv");
  {
    std::ofstream out(path);
    out << "timestamp,position_x,position_y\n1.0,2.0,3.0\n1.1,";
    const std::string chunk(1 << 20, 'x');
    for (int i = 0; i < 100; ++i) out << chunk;
    out << ",3.0\n";
  }
  const double before = kickscope::ssl_log::peak_rss_mib();
  auto r = read_tracking_csv(path, "");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message, path + ":3: a field is longer than 1048576 bytes");
  EXPECT_LT(kickscope::ssl_log::peak_rss_mib(), before + 16.0);
}

TEST(hostile_input_test, a_long_bad_value_is_cut_in_the_message) {
  kickscope::testing::TempDir dir;
  const std::string path = dir.file("ball.csv");
  std::ofstream(path) << "timestamp,position_x,position_y\n1.0," << std::string(5000, 'y') << ",3.0\n";
  auto r = read_tracking_csv(path, "");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message,
            path + ":2: column 'position_x': not a number: '" + std::string(40, 'y') + "... (5000 bytes)'");
}

}  // namespace
}  // namespace kickscope::csv
