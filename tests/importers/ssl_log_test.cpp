// SSL log container: round trips (plain/gzip, indexed or not), index layout, seeking, and every corruption case
// with its exact error text.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>

#include "kickscope/importers/ssl_log.h"
#include "support/temp_dir.h"

namespace kickscope::ssl_log {
namespace {

using kickscope::testing::read_bytes;
using kickscope::testing::TempDir;
using kickscope::testing::write_bytes;

struct Rec {
  int64_t t_ns;
  int32_t type;
  std::string payload;
  bool operator==(const Rec&) const = default;
};

// Every record type of the spec (0-5; 6 is the writer's index), TIGERs' private 1002/1003, kickscope's 10100,
// an empty payload and a large one.
std::vector<Rec> all_types() {
  std::vector<Rec> r;
  int64_t t = 1'782'900'000'000'000'000;
  for (int32_t type : {0, 1, 2, 3, 4, 5, 1002, 1003, 10100}) {
    r.push_back({t, type, "payload of type " + std::to_string(type)});
    t += 16'666'667;
  }
  r.push_back({t, 4, ""});
  r.push_back({t + 1, 3, std::string(300'000, 'x')});
  return r;
}

void write_log(const std::string& path, const std::vector<Rec>& recs, WriterOptions opt) {
  auto w = LogWriter::create(path, opt);
  ASSERT_TRUE(w) << w.error().message;
  for (const auto& r : recs) ASSERT_TRUE(w->write(r.t_ns, r.type, r.payload));
  ASSERT_TRUE(w->finish());
}

ReaderOptions reader_options(int64_t max_record_size, Inflater inflater = Inflater::kIsal) {
  ReaderOptions o;
  o.max_record_size = max_record_size;
  o.inflater = inflater;
  return o;
}

std::vector<Rec> read_log(const std::string& path, ReadEnd* end = nullptr, std::string* error = nullptr,
                          Inflater inflater = Inflater::kIsal) {
  auto reader = LogReader::open(path, reader_options(kDefaultMaxRecordSize, inflater));
  EXPECT_TRUE(reader) << (reader ? "" : reader.error().message);
  if (!reader) return {};
  std::vector<Rec> out;
  Record rec;
  while (reader->next(rec)) {
    out.push_back({rec.receiver_ns, rec.type, std::string(rec.payload.begin(), rec.payload.end())});
  }
  if (end != nullptr) *end = reader->end();
  if (error != nullptr) *error = reader->error() ? reader->error()->message : "";
  return out;
}

// Reads with explicit options; the records, the end and the message.
struct ReadOut {
  std::vector<Rec> recs;
  ReadEnd end = ReadEnd::kNotYet;
  std::string error;
};
ReadOut read_with(Result<LogReader> opened) {
  ReadOut out;
  EXPECT_TRUE(opened) << (opened ? "" : opened.error().message);
  if (!opened) return out;
  LogReader& reader = *opened;
  Record rec;
  while (reader.next(rec))
    out.recs.push_back({rec.receiver_ns, rec.type, std::string(rec.payload.begin(), rec.payload.end())});
  out.end = reader.end();
  out.error = reader.error() ? reader.error()->message : "";
  return out;
}

TEST(ssl_log_test, records_across_chunk_boundaries_read_alike_from_file_thread_memory_and_gzip) {
  // Records are read in place from the source's chunks (1 MiB from a file, 256 KiB from its reading thread or
  // the inflating thread, the whole buffer from memory) and assembled only when they straddle two: payloads of
  // 0 B to 2.5 MiB cross boundaries, and padding records put record headers across a 1 MiB and a 4 MiB
  // boundary (both also boundaries of 256 KiB chunks).
  TempDir dir;
  std::vector<Rec> recs;
  int64_t t = 1'782'900'000'000'000'000;
  size_t end = 16;  // file offset after the last record
  auto add = [&](size_t n) {
    std::string payload(n, '\0');
    for (size_t j = 0; j < n; ++j) payload[j] = static_cast<char>((j * 31 + recs.size()) & 0xff);
    recs.push_back({t, static_cast<int32_t>(recs.size() % 6), std::move(payload)});
    t += 1'000'000;
    end += 16 + n;
  };
  // The next header starts `before` bytes ahead of the next multiple of `chunk`.
  auto header_across = [&](size_t chunk, size_t before) {
    const size_t at = (end / chunk + 1) * chunk - before;
    add(at - end - 16);
  };
  const size_t sizes[] = {0, 1, 7, 1000, 65'535, 300'001, 1'048'576, 13, 2'621'440, 5, 999'983, 16, 524'288};
  size_t cut_record = 0;  // the 2.5 MiB record of the second round
  for (int round = 0; round < 3; ++round) {
    for (size_t n : sizes) {
      if (round == 1 && n == 2'621'440) cut_record = recs.size();
      add(n);
    }
    if (round == 0) header_across(size_t{1} << 20, 7);
    if (round == 1) header_across(size_t{4} << 20, 9);
  }
  std::vector<size_t> starts{16};
  for (const Rec& r : recs) starts.push_back(starts.back() + 16 + r.payload.size());
  auto a_header_straddles = [&](size_t chunk) {
    return std::any_of(starts.begin(), starts.end() - 1, [&](size_t o) { return o / chunk != (o + 15) / chunk; });
  };
  ASSERT_TRUE(a_header_straddles(size_t{1} << 20));
  ASSERT_TRUE(a_header_straddles(size_t{4} << 20));
  write_log(dir.file("c.log"), recs, {});
  write_log(dir.file("c.log.gz"), recs, WriterOptions{true, 1, false});
  const std::vector<uint8_t> bytes = read_bytes(dir.file("c.log"));

  ReaderOptions threaded;
  threaded.background_read = true;
  std::vector<uint8_t> seen;
  threaded.on_file_bytes = [&seen](std::span<const uint8_t> b) { seen.insert(seen.end(), b.begin(), b.end()); };
  ReaderOptions inline_gzip;
  inline_gzip.background_inflate = false;
  for (const char* name : {"c.log", "c.log.gz"}) {
    SCOPED_TRACE(name);
    EXPECT_EQ(read_with(LogReader::open(dir.file(name))).recs, recs);
    EXPECT_EQ(read_with(LogReader::open(dir.file(name), inline_gzip)).recs, recs);
  }
  EXPECT_EQ(read_with(LogReader::open(dir.file("c.log"), threaded)).recs, recs);
  EXPECT_EQ(seen, bytes);  // the reading thread handed over every byte of the file, in order
  EXPECT_EQ(read_with(LogReader::open_buffer("c.log", bytes)).recs, recs);

  // Cut inside the 2.5 MiB record of the second round: the same records and message from every source.
  const size_t keep = cut_record;
  ASSERT_EQ(recs[keep].payload.size(), 2'621'440u);
  const size_t offset = starts[keep];
  const std::string want =
      dir.file("cut.log") + ":" + std::to_string(offset) + ": truncated record: payload has 1000000 of 2621440 bytes";
  std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(offset + 16 + 1'000'000));
  write_bytes(dir.file("cut.log"), cut);
  for (const ReaderOptions& o : {ReaderOptions{}, threaded}) {
    const ReadOut r = read_with(LogReader::open(dir.file("cut.log"), o));
    EXPECT_EQ(r.recs, std::vector<Rec>(recs.begin(), recs.begin() + static_cast<std::ptrdiff_t>(keep)));
    EXPECT_EQ(r.end, ReadEnd::kTruncated);
    EXPECT_EQ(r.error, want);
  }
  const ReadOut m = read_with(LogReader::open_buffer(dir.file("cut.log"), cut));
  EXPECT_EQ(m.recs.size(), keep);
  EXPECT_EQ(m.error, want);
}

/// (gzip level, 0 for a plain log; index trailer). Levels 1-3 are written by ISA-L on a thread of its own, 4-9 by
/// zlib.
class RoundTrip : public ::testing::TestWithParam<std::tuple<int, bool>> {};

TEST_P(RoundTrip, every_record_type_reads_back_identically) {
  const auto [level, index] = GetParam();
  const bool gzip = level > 0;
  TempDir dir;
  const std::string path = dir.file(gzip ? "all.log.gz" : "all.log");
  const auto recs = all_types();
  write_log(path, recs, WriterOptions{gzip, level, index});
  ReadEnd end{};
  std::string error;
  auto got = read_log(path, &end, &error);
  EXPECT_EQ(end, ReadEnd::kEndOfFile) << error;
  if (index) {
    ASSERT_EQ(got.size(), recs.size() + 1);
    EXPECT_EQ(got.back().type, kIndex2021);
    got.pop_back();
  }
  EXPECT_EQ(got, recs);
  const auto bytes = read_bytes(path);
  EXPECT_EQ(bytes.size() >= 2 && bytes[0] == 0x1f && bytes[1] == 0x8b, gzip);
  if (gzip) {
    // A standard gzip stream: zlib inflates it to the bytes of the plain log.
    write_log(dir.file("plain.log"), recs, WriterOptions{false, 0, index});
    gzFile g = gzopen(path.c_str(), "rb");
    ASSERT_NE(g, nullptr);
    std::vector<uint8_t> inflated(read_bytes(dir.file("plain.log")).size() + 1);
    const int n = gzread(g, inflated.data(), static_cast<unsigned>(inflated.size()));
    EXPECT_EQ(gzclose(g), Z_OK);
    inflated.resize(static_cast<size_t>(std::max(n, 0)));
    EXPECT_EQ(inflated, read_bytes(dir.file("plain.log")));
  }
}

INSTANTIATE_TEST_SUITE_P(plain_gzip_indexed, RoundTrip,
                         ::testing::Combine(::testing::Values(0, 1, 3, 6), ::testing::Bool()));

TEST(ssl_log_test, gzip_is_detected_by_magic_not_by_name) {
  TempDir dir;
  const std::string gz_named_plain = dir.file("plain.log.gz");
  const std::string plain_named_gz = dir.file("gzip.log");
  write_log(gz_named_plain, all_types(), WriterOptions{false, 6, false});
  write_log(plain_named_gz, all_types(), WriterOptions{true, 6, false});
  EXPECT_EQ(read_log(gz_named_plain), all_types());
  EXPECT_EQ(read_log(plain_named_gz), all_types());
  EXPECT_FALSE(LogReader::open(gz_named_plain)->compressed());
  EXPECT_TRUE(LogReader::open(plain_named_gz)->compressed());
}

TEST(ssl_log_test, header_and_record_layout_are_big_endian_as_the_spec_says) {
  TempDir dir;
  const std::string path = dir.file("one.log");
  write_log(path, {{0x0102030405060708, 4, "ab"}}, WriterOptions{});
  const std::vector<uint8_t> expected = {'S', 'S', 'L', '_', 'L', 'O', 'G', '_', 'F', 'I', 'L', 'E', 0, 0, 0, 1,   1,
                                         2,   3,   4,   5,   6,   7,   8,   0,   0,   0,   4,   0,   0, 0, 2, 'a', 'b'};
  EXPECT_EQ(read_bytes(path), expected);
}

TEST(ssl_log_test, index_trailer_is_laid_out_byte_for_byte) {
  TempDir dir;
  const std::string path = dir.file("indexed.log");
  const auto recs = all_types();
  write_log(path, recs, WriterOptions{false, 6, true});
  const auto bytes = read_bytes(path);
  // Expected offsets: 16, then each record adds 16 + payload size.
  std::vector<int64_t> offsets;
  int64_t off = 16;
  for (const auto& r : recs) {
    offsets.push_back(off);
    off += 16 + static_cast<int64_t>(r.payload.size());
  }
  const size_t k = offsets.size();
  const size_t index_start = static_cast<size_t>(off);
  ASSERT_EQ(bytes.size(), index_start + 16 + 8 * k + 15);
  auto be64 = [&](size_t at) {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | bytes[at + static_cast<size_t>(i)];
    return static_cast<int64_t>(v);
  };
  auto be32 = [&](size_t at) { return static_cast<int32_t>(be64(at - 4) & 0xffffffff); };
  EXPECT_EQ(be64(index_start), 0);
  EXPECT_EQ(be32(index_start + 8), 6);
  EXPECT_EQ(be32(index_start + 12), static_cast<int32_t>(8 * k + 15));
  for (size_t i = 0; i < k; ++i) EXPECT_EQ(be64(index_start + 16 + 8 * i), offsets[i]) << "entry " << i;
  EXPECT_EQ(be64(index_start + 16 + 8 * k), static_cast<int64_t>(16 + 8 * k + 15));
  EXPECT_EQ(std::string(bytes.end() - 7, bytes.end()), "INDEXED");

  auto reader = LogReader::open(path);
  ASSERT_TRUE(reader);
  EXPECT_TRUE(reader->has_index_trailer());
  auto idx = reader->read_index();
  ASSERT_TRUE(idx) << idx.error().message;
  EXPECT_EQ(*idx, offsets);
}

TEST(ssl_log_test, seek_to_time_uses_the_index) {
  TempDir dir;
  const std::string path = dir.file("seek.log");
  std::vector<Rec> recs;
  for (int i = 0; i < 1000; ++i) recs.push_back({1'000'000'000LL * i, 4, std::to_string(i)});
  write_log(path, recs, WriterOptions{false, 6, true});
  auto reader = LogReader::open(path);
  ASSERT_TRUE(reader);
  ASSERT_TRUE(reader->seek_to_time(500'500'000'000));
  Record rec;
  ASSERT_TRUE(reader->next(rec));
  EXPECT_EQ(rec.receiver_ns, 501'000'000'000);
  EXPECT_EQ(std::string(rec.payload.begin(), rec.payload.end()), "501");
  ASSERT_TRUE(reader->seek_to_time(0));
  ASSERT_TRUE(reader->next(rec));
  EXPECT_EQ(rec.receiver_ns, 0);
  ASSERT_TRUE(reader->seek_to_time(2'000'000'000'000));
  ASSERT_TRUE(reader->next(rec));
  EXPECT_EQ(rec.type, kIndex2021);
  EXPECT_FALSE(reader->next(rec));
  EXPECT_EQ(reader->end(), ReadEnd::kEndOfFile);
}

TEST(ssl_log_test, index_is_refused_on_compressed_and_unindexed_logs) {
  TempDir dir;
  write_log(dir.file("a.log.gz"), all_types(), WriterOptions{true, 6, true});
  write_log(dir.file("b.log"), all_types(), WriterOptions{false, 6, false});
  auto gz = LogReader::open(dir.file("a.log.gz"));
  EXPECT_EQ(gz->read_index().error().message, dir.file("a.log.gz") + ": the index cannot be used in a compressed log");
  auto plain = LogReader::open(dir.file("b.log"));
  EXPECT_EQ(plain->read_index().error().message,
            dir.file("b.log") + ": the log has no index (it does not end in 'INDEXED')");
}

// ----- corruption: every case ends with a clean error naming the file and offset, keeping what came before.

std::vector<uint8_t> valid_plain(const TempDir& dir, int records = 3) {
  const std::string p = dir.file("valid.log");
  std::vector<Rec> recs;
  for (int i = 0; i < records; ++i) recs.push_back({i, 4, std::string(10, static_cast<char>('a' + i))});
  write_log(p, recs, WriterOptions{});
  return read_bytes(p);
}

std::string open_error(const std::string& path) {
  auto r = LogReader::open(path);
  return r ? std::string("(opened)") : r.error().message;
}

TEST(ssl_log_corruption_test, wrong_magic) {
  TempDir dir;
  auto b = valid_plain(dir);
  std::memcpy(b.data(), "SSL_LOG_FIL\0", 12);
  write_bytes(dir.file("x.log"), b);
  EXPECT_EQ(open_error(dir.file("x.log")),
            dir.file("x.log") + ":0: not an SSL log file: expected 'SSL_LOG_FILE', found 'SSL_LOG_FIL\\x00'");
}

TEST(ssl_log_corruption_test, unsupported_version) {
  TempDir dir;
  auto b = valid_plain(dir);
  b[15] = 2;
  write_bytes(dir.file("x.log"), b);
  EXPECT_EQ(open_error(dir.file("x.log")),
            dir.file("x.log") + ":12: unsupported log version 2 (kickscope reads version 1)");
}

TEST(ssl_log_corruption_test, legacy_version_0_is_recognised) {
  TempDir dir;
  std::vector<uint8_t> b = {0, 0, 0, 24};
  for (char c : std::string("SSL_LOG_FILE")) {
    b.push_back(0);
    b.push_back(static_cast<uint8_t>(c));
  }
  for (int i = 0; i < 4; ++i) b.push_back(0);
  write_bytes(dir.file("old.log"), b);
  EXPECT_EQ(open_error(dir.file("old.log")),
            dir.file("old.log") +
                ":0: legacy SSL log format version 0 (Qt-serialised header) is not supported; convert it to version 1 "
                "with ssl-logtools' logconvert");
}

TEST(ssl_log_corruption_test, truncated_header_and_empty_and_missing_files) {
  TempDir dir;
  auto b = valid_plain(dir);
  b.resize(9);
  write_bytes(dir.file("x.log"), b);
  EXPECT_EQ(open_error(dir.file("x.log")), dir.file("x.log") + ":9: truncated header (9 of 16 bytes)");
  write_bytes(dir.file("empty.log"), {});
  EXPECT_EQ(open_error(dir.file("empty.log")), dir.file("empty.log") + ":0: empty file, not an SSL log");
  EXPECT_EQ(open_error(dir.file("missing.log")), dir.file("missing.log") + ": cannot open: No such file or directory");
  EXPECT_EQ(open_error(dir.path().string()), dir.path().string() + ": is a directory");
}

TEST(ssl_log_corruption_test, truncated_record_header_keeps_the_records_before) {
  TempDir dir;
  auto b = valid_plain(dir);  // records at 16, 42, 68; each 26 bytes
  b.resize(68 + 5);
  write_bytes(dir.file("x.log"), b);
  ReadEnd end{};
  std::string err;
  EXPECT_EQ(read_log(dir.file("x.log"), &end, &err).size(), 2u);
  EXPECT_EQ(end, ReadEnd::kTruncated);
  EXPECT_EQ(err, dir.file("x.log") + ":68: truncated record header (5 of 16 bytes)");
}

TEST(ssl_log_corruption_test, truncated_payload_keeps_the_records_before) {
  TempDir dir;
  auto b = valid_plain(dir);
  b.resize(68 + 16 + 4);
  write_bytes(dir.file("x.log"), b);
  ReadEnd end{};
  std::string err;
  EXPECT_EQ(read_log(dir.file("x.log"), &end, &err).size(), 2u);
  EXPECT_EQ(end, ReadEnd::kTruncated);
  EXPECT_EQ(err, dir.file("x.log") + ":68: truncated record: payload has 4 of 10 bytes");
}

TEST(ssl_log_corruption_test, negative_size) {
  TempDir dir;
  auto b = valid_plain(dir);
  b[42 + 12] = 0xff;  // size of the second record -> 0xff00000a
  write_bytes(dir.file("x.log"), b);
  ReadEnd end{};
  std::string err;
  EXPECT_EQ(read_log(dir.file("x.log"), &end, &err).size(), 1u);
  EXPECT_EQ(end, ReadEnd::kCorrupt);
  EXPECT_EQ(err, dir.file("x.log") + ":42: record size -16777206 is negative");
}

TEST(ssl_log_corruption_test, absurd_size_is_refused_without_allocating_it) {
  TempDir dir;
  auto b = valid_plain(dir);
  b[42 + 12] = 0x7f;  // 2 GB
  write_bytes(dir.file("x.log"), b);
  ReadEnd end{};
  std::string err;
  EXPECT_EQ(read_log(dir.file("x.log"), &end, &err).size(), 1u);
  EXPECT_EQ(end, ReadEnd::kCorrupt);
  EXPECT_EQ(
      err, dir.file("x.log") + ":42: record size 2130706442 exceeds the limit of 67108864 bytes (corrupt size field?)");
}

TEST(ssl_log_corruption_test, size_under_the_cap_but_past_the_end_is_truncation) {
  TempDir dir;
  auto b = valid_plain(dir);
  b[68 + 12] = 0x03;  // third record claims 50 MB; the file ends 10 bytes later
  write_bytes(dir.file("x.log"), b);
  ReadEnd end{};
  std::string err;
  EXPECT_EQ(read_log(dir.file("x.log"), &end, &err).size(), 2u);
  EXPECT_EQ(end, ReadEnd::kTruncated);
  EXPECT_EQ(err, dir.file("x.log") + ":68: truncated record: payload has 10 of 50331658 bytes");
}

TEST(ssl_log_corruption_test, configurable_size_cap) {
  TempDir dir;
  valid_plain(dir);
  auto reader = LogReader::open(dir.file("valid.log"), reader_options(5));
  ASSERT_TRUE(reader);
  Record rec;
  EXPECT_FALSE(reader->next(rec));
  EXPECT_EQ(reader->error()->message,
            dir.file("valid.log") + ":16: record size 10 exceeds the limit of 5 bytes (corrupt size field?)");
}

std::vector<uint8_t> gzip_of(const std::vector<uint8_t>& raw) {
  TempDir dir;
  const std::string p = dir.file("g.gz");
  gzFile g = gzopen(p.c_str(), "wb6");
  gzwrite(g, raw.data(), static_cast<unsigned>(raw.size()));
  gzclose(g);
  return read_bytes(p);
}

class GzipCorruption : public ::testing::TestWithParam<Inflater> {};

TEST_P(GzipCorruption, truncated_gzip_keeps_the_records_before) {
  const Inflater inflater = GetParam();
  TempDir dir;
  std::vector<Rec> recs;
  for (int i = 0; i < 2000; ++i) recs.push_back({i, 4, std::to_string(i * 7919)});
  write_log(dir.file("full.log.gz"), recs, WriterOptions{true, 6, false});
  auto b = read_bytes(dir.file("full.log.gz"));
  const size_t cut = b.size() / 2;
  b.resize(cut);
  write_bytes(dir.file("x.log.gz"), b);
  ReadEnd end{};
  std::string err;
  const auto got = read_log(dir.file("x.log.gz"), &end, &err, inflater);
  EXPECT_GT(got.size(), 100u);
  EXPECT_LT(got.size(), 2000u);
  for (size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], recs[i]);
  EXPECT_EQ(end, ReadEnd::kTruncated);
  EXPECT_NE(err.find(dir.file("x.log.gz") + ":"), std::string::npos) << err;
  EXPECT_NE(err.find("gzip stream is truncated"), std::string::npos) << err;
}

TEST_P(GzipCorruption, gzip_crc_error) {
  const Inflater inflater = GetParam();
  TempDir dir;
  auto raw = valid_plain(dir);
  auto gz = gzip_of(raw);
  gz[gz.size() - 8] ^= 0xff;  // the CRC-32 in the gzip trailer
  write_bytes(dir.file("x.log.gz"), gz);
  ReadEnd end{};
  std::string err;
  read_log(dir.file("x.log.gz"), &end, &err, inflater);
  EXPECT_EQ(end, ReadEnd::kCorrupt);
  // zlib detects the mismatch once it has read the 4-byte CRC, before the 4-byte length; ISA-L after both.
  const size_t at = inflater == Inflater::kZlib ? gz.size() - 4 : gz.size();
  EXPECT_EQ(err, dir.file("x.log.gz") + ":" + std::to_string(at) + ": gzip data is corrupt (incorrect data check)");
}

TEST_P(GzipCorruption, concatenated_gzip_members_are_one_stream_and_garbage_after_is_reported) {
  const Inflater inflater = GetParam();
  TempDir dir;
  auto raw = valid_plain(dir, 4);
  const std::vector<uint8_t> first(raw.begin(), raw.begin() + 42);
  const std::vector<uint8_t> second(raw.begin() + 42, raw.end());
  auto a = gzip_of(first);
  auto b = gzip_of(second);
  a.insert(a.end(), b.begin(), b.end());
  write_bytes(dir.file("multi.log.gz"), a);
  ReadEnd end{};
  EXPECT_EQ(read_log(dir.file("multi.log.gz"), &end, nullptr, inflater).size(), 4u);
  EXPECT_EQ(end, ReadEnd::kEndOfFile);
  const size_t good = a.size();
  a.push_back('J');
  a.push_back('U');
  write_bytes(dir.file("junk.log.gz"), a);
  std::string err;
  EXPECT_EQ(read_log(dir.file("junk.log.gz"), &end, &err, inflater).size(), 4u);
  EXPECT_EQ(end, ReadEnd::kCorrupt);
  EXPECT_EQ(err, dir.file("junk.log.gz") + ":" + std::to_string(good) +
                     ": data after the end of the gzip stream is not gzip");
}

INSTANTIATE_TEST_SUITE_P(isal_and_zlib, GzipCorruption, ::testing::Values(Inflater::kIsal, Inflater::kZlib));

TEST(ssl_log_writer_test, unwritable_output_is_an_error_and_an_unfinished_writer_leaves_no_file) {
  TempDir dir;
  auto bad = LogWriter::create(dir.file("no/such/dir/x.log"));
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().message, dir.file("no/such/dir/x.log") + ": cannot create: No such file or directory");
  {
    auto w = LogWriter::create(dir.file("half.log"));
    ASSERT_TRUE(w);
    ASSERT_TRUE(w->write(1, 4, std::string("abc")));
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace kickscope::ssl_log
