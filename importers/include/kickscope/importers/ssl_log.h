// The SSL_LOG_FILE container (docs/formats.md, Container): a streaming reader for plain and
// gzip-compressed logs, and a writer with optional gzip and index trailer.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kickscope/core/result.h"

namespace kickscope::ssl_log {

/// Record types (docs/formats.md, Message types) and kickscope's private telemetry record.
enum MessageType : int32_t {
  kBlank = 0,
  kUnknown = 1,
  kVision2010 = 2,
  kRefbox2013 = 3,
  kVision2014 = 4,
  kTracker2020 = 5,
  kIndex2021 = 6,
  /// kickscope robot commands + telemetry (kickscope.pb.RobotTelemetryPacket); other readers skip it.
  kKickscopeTelemetry = 10100,
};

/// Name of a record type ("vision-2014", ...; "unknown-1002" for types the log format does not define).
std::string type_name(int32_t type);
bool is_standard_type(int32_t type);

inline constexpr std::string_view kMagic = "SSL_LOG_FILE";
inline constexpr size_t kHeaderSize = 16;
inline constexpr size_t kRecordHeaderSize = 16;
inline constexpr std::string_view kIndexMarker = "INDEXED";
inline constexpr int64_t kDefaultMaxRecordSize = int64_t{64} << 20;

/// The gzip decompressor: ISA-L's igzip (default, several times faster) or zlib (the reference).
enum class Inflater : uint8_t { kIsal, kZlib };

struct ReaderOptions {
  /// Records claiming more payload bytes than this are treated as corruption (not allocated).
  int64_t max_record_size = kDefaultMaxRecordSize;
  Inflater inflater = Inflater::kIsal;
  /// Decompress on a background thread (a bounded queue of 16 x 256 KiB), so that decoding and analysis on the
  /// calling thread overlap with it. Compressed files only.
  bool background_inflate = true;
  /// Plain files: read on a background thread as well (the same kind of queue, 8 x 256 KiB), and hand each
  /// buffer read to `on_file_bytes` there, in file order from byte 0 (e.g. for a digest of the file).
  bool background_read = false;
  std::function<void(std::span<const uint8_t>)> on_file_bytes;
};

/// One record. `payload` points into the reader's buffer and is valid until the next call to next().
struct Record {
  int64_t receiver_ns = 0;  ///< receiver wall clock, ns since the Unix epoch
  int32_t type = 0;
  uint64_t offset = 0;  ///< byte offset of the record header in the (uncompressed) log
  std::span<const uint8_t> payload;
};

/// Why reading stopped.
enum class ReadEnd : uint8_t {
  kNotYet,     ///< more records may follow
  kEndOfFile,  ///< clean end
  kTruncated,  ///< the file ends inside a record or inside the gzip stream
  kCorrupt,    ///< a record header is impossible (negative or absurd size), or the gzip data is corrupt
  kIoError,    ///< the operating system failed a read
};

std::string_view to_string(ReadEnd end);

class ByteSource;

/// Whether the file starts with the gzip magic (1f 8b), as LogReader decides; false if it cannot be read.
bool is_gzip_file(const std::string& path);

/// Streams the records of one log in constant memory (bounded by the largest record actually present).
/// The gzip decision is made from the first bytes (1f 8b), never from the file name.
class LogReader {
 public:
  /// Opens `path` and reads the 16-byte header. Errors: missing file, wrong magic, legacy version-0 file,
  /// unsupported version, truncated header; all as "path:offset: what".
  static Result<LogReader> open(const std::string& path, const ReaderOptions& options = {});
  /// Reads a log held in memory (`name` stands for the path in messages); `data` must outlive the reader.
  static Result<LogReader> open_buffer(const std::string& name, std::span<const uint8_t> data,
                                       const ReaderOptions& options = {});

  LogReader(LogReader&&) noexcept;
  LogReader& operator=(LogReader&&) noexcept;
  ~LogReader();

  /// Reads the next record; false at the end of the log or at a fault that ends the read. After false,
  /// end() says why and error() holds the message for anything but kEndOfFile.
  bool next(Record& record);

  ReadEnd end() const { return end_; }
  const std::optional<Error>& error() const { return error_; }

  const std::string& path() const { return path_; }
  int32_t version() const { return version_; }
  bool compressed() const { return compressed_; }
  /// Bytes of the uncompressed log consumed so far (header included).
  uint64_t offset() const { return offset_; }
  /// Bytes of the file read so far (equals offset() for plain files).
  uint64_t file_offset() const;
  uint64_t file_size() const { return file_size_; }

  /// For plain files: whether the file ends in an index trailer (last 7 bytes "INDEXED").
  bool has_index_trailer() const;
  /// For plain indexed files: the record offsets of the index (docs/formats.md, Index trailer), validated
  /// against the file size.
  Result<std::vector<int64_t>> read_index() const;
  /// For plain indexed files: positions the reader on the first record with receiver_ns >= t_ns (binary
  /// search over the index; receiver timestamps are assumed non-decreasing).
  Status seek_to_time(int64_t t_ns);
  /// For plain files: positions the reader on the record header at byte `offset`.
  Status seek(uint64_t offset);

 private:
  LogReader() = default;
  static Result<LogReader> start(LogReader r);
  bool fail(ReadEnd end, std::string message);
  // Makes `n` bytes available at buf_pos_ (copied from the source's chunks); false at end of data (with
  // available bytes fewer than n).
  bool fill(size_t n);

  std::string path_;
  ReaderOptions options_;
  std::unique_ptr<ByteSource> source_;
  // Records lie in the source's current chunk (no copy) unless one straddles two chunks: then it is assembled
  // in buf_.
  std::span<const uint8_t> chunk_;
  size_t chunk_pos_ = 0;
  std::vector<uint8_t> buf_;
  size_t buf_pos_ = 0;
  size_t buf_len_ = 0;
  uint64_t offset_ = 0;
  uint64_t file_size_ = 0;
  int32_t version_ = 0;
  bool compressed_ = false;
  ReadEnd end_ = ReadEnd::kNotYet;
  std::optional<Error> error_;
};

struct WriterOptions {
  bool gzip = false;
  int gzip_level = 6;
  /// Append the index trailer (spec 1.5). Offsets refer to the uncompressed stream.
  bool index = false;
};

/// Writes a version-1 log. The file appears under its name only when finish() succeeds; until then it is a
/// hidden temporary next to it, removed if the writer is destroyed unfinished (no half files).
class LogWriter {
 public:
  static Result<LogWriter> create(const std::string& path, const WriterOptions& options = {});

  LogWriter(LogWriter&&) noexcept;
  LogWriter& operator=(LogWriter&&) noexcept;
  ~LogWriter();

  Status write(int64_t receiver_ns, int32_t type, std::span<const uint8_t> payload);
  Status write(int64_t receiver_ns, int32_t type, std::string_view payload) {
    return write(receiver_ns, type,
                 std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(payload.data()), payload.size()));
  }
  /// Writes the index trailer if asked for, flushes, and renames the temporary file into place.
  Status finish();

  uint64_t bytes_written() const { return offset_; }
  uint64_t records_written() const { return records_; }

 private:
  struct Sink;
  LogWriter();
  Status put(const void* data, size_t n);

  std::string path_;
  std::string temp_path_;
  WriterOptions options_;
  std::unique_ptr<Sink> sink_;
  std::vector<int64_t> index_;
  uint64_t offset_ = 0;
  uint64_t records_ = 0;
  bool finished_ = false;
};

}  // namespace kickscope::ssl_log
