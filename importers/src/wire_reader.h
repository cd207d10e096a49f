// The reader of protobuf's wire format behind the importers' quick scans (vision frames, tracker packets, the
// referee's float check): the few reads those scans make, each taking exactly what protobuf's CodedInputStream
// takes on an array (tests/importers/wire_reader_test.cpp compares the two).
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <string>

namespace kickscope::ssl_log {

/// Fields of one serialised message in memory, read in order. Every read says false on bytes protobuf's
/// CodedInputStream would not take there (a varint of more than 10 bytes, a read past the end of the bytes) or
/// that run past the end of the current (sub-)message; a scan that gets false leaves the packet to the generated
/// parser, which judges it. A varint's bits beyond 64 (a tag's beyond 32) are dropped, as CodedInputStream drops
/// them. The bytes must outlive the reader and be at most INT32_MAX long.
class WireReader {
 public:
  explicit WireReader(std::span<const uint8_t> bytes)
      : begin_(bytes.data()), p_(bytes.data()), last_(bytes.data() + bytes.size()), end_(last_) {}
  WireReader(const WireReader&) = delete;
  WireReader& operator=(const WireReader&) = delete;

  /// Whether the current (sub-)message has no bytes left.
  bool at_end() const { return p_ >= end_; }

  /// The next field's tag, (field number << 3) | wire type; false for a malformed tag or field number 0.
  bool tag(uint32_t& tag) {
    if (p_ < last_ && *p_ < 0x80u) {
      tag = *p_++;
      return tag >= 8u;
    }
    uint64_t v = 0;
    if (!varint(v)) return false;
    tag = static_cast<uint32_t>(v);
    return tag >= 8u;
  }
  bool varint(uint64_t& v) {
    const uint8_t* q = p_;
    if (q < last_ && *q < 0x80u) {
      v = *q;
      p_ = q + 1;
      return true;
    }
    uint64_t r = 0;
    for (int i = 0; i < 10; ++i) {
      if (q == last_) return false;
      const uint64_t b = *q++;
      r |= (b & 0x7fu) << (7 * i);
      if (b < 0x80u) {
        v = r;
        p_ = q;
        return true;
      }
    }
    return false;
  }
  /// A varint that must fit 32 bits (protobuf's uint32 fields).
  bool uint32(uint32_t& out) {
    uint64_t v = 0;
    if (!varint(v) || v > std::numeric_limits<uint32_t>::max()) return false;
    out = static_cast<uint32_t>(v);
    return true;
  }
  bool fixed32(uint32_t& bits) {
    if (last_ - p_ < 4) return false;
    std::memcpy(&bits, p_, 4);  // little-endian host (x86-64, aarch64)
    p_ += 4;
    return true;
  }
  bool fixed64(uint64_t& bits) {
    if (last_ - p_ < 8) return false;
    std::memcpy(&bits, p_, 8);
    p_ += 8;
    return true;
  }

  /// A length-delimited field's bytes (a string, bytes, a packed array or a message), copied.
  bool bytes(std::string& out) {
    size_t len = 0;
    if (!length(len)) return false;
    out.assign(reinterpret_cast<const char*>(p_), len);
    p_ += len;
    return true;
  }
  /// A length-delimited field's bytes, not copied: a view into the reader's bytes.
  bool bytes(std::span<const uint8_t>& out) {
    size_t len = 0;
    if (!length(len)) return false;
    out = std::span<const uint8_t>(p_, len);
    p_ += len;
    return true;
  }
  /// A length-delimited field read as a message by `body` (which reads until at_end()) up to its end. (Reads
  /// inside are bounded by the whole bytes, as CodedInputStream's without a limit: a read that runs past the
  /// message's end makes the body end beyond it, and the answer false.)
  template <class Body>
  bool nested(Body&& body) {
    size_t len = 0;
    if (!length(len)) return false;
    const uint8_t* outer_end = end_;
    end_ = p_ + len;
    if (!body() || p_ != end_) return false;
    end_ = outer_end;
    return true;
  }

  /// Bytes read so far (CodedInputStream::CurrentPosition).
  int position() const { return static_cast<int>(p_ - begin_); }

 private:
  /// A length that fits the current (sub-)message.
  bool length(size_t& len) {
    uint64_t v = 0;
    if (!varint(v) || end_ < p_ || v > static_cast<uint64_t>(end_ - p_)) return false;
    len = static_cast<size_t>(v);
    return true;
  }

  const uint8_t* begin_;
  const uint8_t* p_;     ///< the next byte
  const uint8_t* last_;  ///< the end of the bytes
  const uint8_t* end_;   ///< where the current (sub-)message ends
};

}  // namespace kickscope::ssl_log
