// The quick scans' wire reader against protobuf's CodedInputStream: the same answer, value and position for
// every read, on random bytes and on the edges of varints (10 bytes, bits beyond 64, truncation).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "../../importers/src/wire_reader.h"
#include "google/protobuf/io/coded_stream.h"

namespace kickscope::ssl_log {
namespace {

/// Reads `bytes` with both readers by the same sequence of operations (chosen by `ops`); false at the first
/// difference, with `what` saying which.
bool same_reads(const std::vector<uint8_t>& bytes, const std::vector<int>& ops, std::string& what) {
  WireReader w(bytes);
  google::protobuf::io::CodedInputStream c(bytes.data(), static_cast<int>(bytes.size()));
  for (size_t i = 0; i < ops.size(); ++i) {
    bool a = false, b = false;
    uint64_t va = 0, vb = 0;
    switch (ops[i]) {
      case 0: {
        uint32_t t = 0;
        a = w.tag(t);
        va = t;
        vb = c.ReadTag();
        b = vb >= 8u;
        if (!a || !b) va = vb = 0;  // a refused tag's value is not used
        break;
      }
      case 1:
        a = w.varint(va);
        b = c.ReadVarint64(&vb);
        break;
      case 2: {
        uint32_t x = 0, y = 0;
        a = w.fixed32(x);
        b = c.ReadLittleEndian32(&y);
        va = x;
        vb = y;
        break;
      }
      default:
        a = w.fixed64(va);
        b = c.ReadLittleEndian64(&vb);
        break;
    }
    if (a != b || (a && va != vb) || (a && w.position() != c.CurrentPosition())) {
      what = "op " + std::to_string(i) + " (" + std::to_string(ops[i]) + ")";
      return false;
    }
    if (!a) return true;  // both refused: the scan stops here
  }
  return true;
}

TEST(wire_reader_test, reads_what_coded_input_stream_reads) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> op(0, 3), len(0, 40), byte(0, 255), kind(0, 3);
  int compared = 0;
  for (int run = 0; run < 20000; ++run) {
    std::vector<uint8_t> bytes(static_cast<size_t>(len(rng)));
    // Mostly continuation bytes in some runs, so that long and overlong varints come up.
    const int k = kind(rng);
    for (auto& b : bytes) b = static_cast<uint8_t>(k == 0 ? (byte(rng) | 0x80) : k == 1 ? byte(rng) & 0x7f : byte(rng));
    if (k == 0 && !bytes.empty()) bytes[bytes.size() / 2] &= 0x7f;
    std::vector<int> ops(12);
    for (auto& o : ops) o = k < 2 ? op(rng) % 2 : op(rng);
    std::string what;
    ASSERT_TRUE(same_reads(bytes, ops, what)) << "run " << run << ": " << what;
    ++compared;
  }
  EXPECT_EQ(compared, 20000);
}

TEST(wire_reader_test, varint_edges_match_coded_input_stream) {
  std::vector<std::vector<uint8_t>> cases = {
      {0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x01},        // 2^64 - 1
      {0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x7f},        // bits beyond 64
      {0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x01},  // 11 bytes
      {0x80, 0x80, 0x80},                                                  // truncated
      {0x88, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x00},        // a tag of 10 bytes
      {0xff, 0xff, 0xff, 0xff, 0x7f},                                      // a tag beyond 32 bits
  };
  for (const auto& c : cases) {
    for (int o = 0; o < 2; ++o) {
      std::string what;
      EXPECT_TRUE(same_reads(c, {o, o}, what)) << what;
    }
  }
}

}  // namespace
}  // namespace kickscope::ssl_log
