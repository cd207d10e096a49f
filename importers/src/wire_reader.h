// The reader of protobuf's wire format behind the importers' quick scans (vision frames, tracker packets, the
// referee's float check): protobuf's own CodedInputStream, with the few reads those scans make.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <string>

#include "google/protobuf/io/coded_stream.h"

namespace kickscope::ssl_log {

/// Fields of one serialised message in memory, read in order through protobuf's CodedInputStream. Every read
/// says false on bytes protobuf's parser would not take there or that run past the end of the current
/// (sub-)message; a scan that gets false leaves the packet to the generated parser, which judges it. The bytes
/// must outlive the reader and be at most INT32_MAX long.
class WireReader {
 public:
  explicit WireReader(std::span<const uint8_t> bytes)
      : in_(bytes.data(), static_cast<int>(bytes.size())), data_(bytes.data()), end_(static_cast<int>(bytes.size())) {}
  WireReader(const WireReader&) = delete;
  WireReader& operator=(const WireReader&) = delete;

  /// Whether the current (sub-)message has no bytes left.
  bool at_end() const { return in_.CurrentPosition() >= end_; }
  /// How many bytes have been read, from the start of the bytes.
  size_t position() const { return static_cast<size_t>(in_.CurrentPosition()); }

  /// The next field's tag, (field number << 3) | wire type; false for a malformed tag or field number 0.
  bool tag(uint32_t& tag) {
    tag = in_.ReadTag();
    return tag >= 8u;
  }
  bool varint(uint64_t& v) { return in_.ReadVarint64(&v); }
  /// A varint that must fit 32 bits (protobuf's uint32 fields).
  bool uint32(uint32_t& out) {
    uint64_t v = 0;
    if (!in_.ReadVarint64(&v) || v > std::numeric_limits<uint32_t>::max()) return false;
    out = static_cast<uint32_t>(v);
    return true;
  }
  bool fixed32(uint32_t& bits) { return in_.ReadLittleEndian32(&bits); }
  bool fixed64(uint64_t& bits) { return in_.ReadLittleEndian64(&bits); }

  /// A length-delimited field's bytes (a string, bytes, a packed array or a message), copied.
  bool bytes(std::string& out) {
    int len = 0;
    return length(len) && in_.ReadString(&out, len);
  }
  /// A length-delimited field's bytes, not copied: a view into the reader's bytes.
  bool bytes(std::span<const uint8_t>& out) {
    int len = 0;
    if (!length(len)) return false;
    out = std::span<const uint8_t>(data_ + in_.CurrentPosition(), static_cast<size_t>(len));
    return in_.Skip(len);
  }
  /// A length-delimited field read as a message by `body` (which reads until at_end()) up to its end. (The
  /// end is kept here rather than as a CodedInputStream limit, whose push and pop cost more than the reads of a
  /// small message: a read that runs past it makes the body end beyond it, and the answer false.)
  template <class Body>
  bool nested(Body&& body) {
    int len = 0;
    if (!length(len)) return false;
    const int outer_end = end_;
    end_ = in_.CurrentPosition() + len;
    if (!body() || in_.CurrentPosition() != end_) return false;
    end_ = outer_end;
    return true;
  }

 private:
  /// A length that fits the current (sub-)message.
  bool length(int& len) {
    uint64_t v = 0;
    if (!in_.ReadVarint64(&v) || v > static_cast<uint64_t>(end_ - in_.CurrentPosition())) return false;
    len = static_cast<int>(v);
    return true;
  }

  google::protobuf::io::CodedInputStream in_;
  const uint8_t* data_;  ///< the bytes in_ reads (position 0)
  int end_;              ///< where the current (sub-)message ends, as a position of in_
};

}  // namespace kickscope::ssl_log
