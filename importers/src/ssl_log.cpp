// SSL_LOG_FILE reader and writer (container layout, index trailer and legacy version 0: docs/formats.md).
#include "kickscope/importers/ssl_log.h"

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "byte_source.h"
#include "file_sink.h"

namespace kickscope::ssl_log {

namespace {

constexpr size_t kInitialBuffer = size_t{1} << 16;  // for records that straddle two chunks

int64_t get_be64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return static_cast<int64_t>(v);
}

int32_t get_be32(const uint8_t* p) {
  const uint32_t v = (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
  return static_cast<int32_t>(v);
}

void put_be64(uint8_t* p, int64_t value) {
  const auto v = static_cast<uint64_t>(value);
  for (int i = 0; i < 8; ++i) p[i] = static_cast<uint8_t>(v >> (56 - 8 * i));
}

void put_be32(uint8_t* p, int32_t value) {
  const auto v = static_cast<uint32_t>(value);
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (24 - 8 * i));
}

/// The record whose header (its size already checked) starts at `h`, the payload right after it.
Record record_at(const uint8_t* h, uint64_t offset) {
  Record r;
  r.receiver_ns = get_be64(h);
  r.type = get_be32(h + 8);
  r.offset = offset;
  r.payload = std::span<const uint8_t>(h + kRecordHeaderSize, static_cast<size_t>(get_be32(h + 12)));
  return r;
}

std::string where(const std::string& path, uint64_t offset) {
  return path + ":" + std::to_string(offset) + ": ";
}

// Printable rendering of bytes for error messages ("SSL_LOG_FIL\x00").
std::string printable(const uint8_t* p, size_t n) {
  std::string s;
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = p[i];
    if (c >= 0x20 && c < 0x7f && c != '\\' && c != '\'') {
      s.push_back(static_cast<char>(c));
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      s += hex;
    }
  }
  return s;
}

// The legacy version-0 header starts with a Qt QString: uint32 BE byte length (24) and UTF-16BE "SSL_...".
bool looks_like_legacy_v0(const uint8_t* p, size_t n) {
  static constexpr uint8_t kStart[] = {0x00, 0x00, 0x00, 0x18, 0x00, 'S', 0x00, 'S', 0x00, 'L'};
  return n >= sizeof kStart && std::memcmp(p, kStart, sizeof kStart) == 0;
}

}  // namespace

std::string type_name(int32_t type) {
  switch (type) {
    case kBlank:
      return "blank";
    case kUnknown:
      return "unknown";
    case kVision2010:
      return "vision-2010";
    case kRefbox2013:
      return "referee";
    case kVision2014:
      return "vision";
    case kTracker2020:
      return "tracker";
    case kIndex2021:
      return "index";
    case kKickscopeTelemetry:
      return "kickscope-telemetry";
    default:
      return "type-" + std::to_string(type);
  }
}

bool is_standard_type(int32_t type) {
  return type >= kBlank && type <= kIndex2021;
}

std::string_view to_string(ReadEnd end) {
  switch (end) {
    case ReadEnd::kNotYet:
      return "reading";
    case ReadEnd::kEndOfFile:
      return "end of file";
    case ReadEnd::kTruncated:
      return "truncated";
    case ReadEnd::kCorrupt:
      return "corrupt";
    case ReadEnd::kIoError:
      return "I/O error";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------------------
// Reader

LogReader::LogReader(LogReader&&) noexcept = default;
LogReader& LogReader::operator=(LogReader&&) noexcept = default;
LogReader::~LogReader() = default;

namespace {

// The gzip magic (1f 8b) at the start of the file, read without moving the file position.
bool starts_with_gzip_magic(int fd) {
  uint8_t magic[2] = {0, 0};
  return ::pread(fd, magic, 2, 0) == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
}

}  // namespace

bool is_gzip_file(const std::string& path) {
  uint64_t size = 0;
  auto fd = open_for_reading(path, size);
  return fd && starts_with_gzip_magic(fd->get());
}

Result<LogReader> LogReader::open(const std::string& path, const ReaderOptions& options) {
  uint64_t size = 0;
  auto fd = open_for_reading(path, size);
  if (!fd) return fd.error();

  LogReader r;
  r.path_ = path;
  r.options_ = options;
  r.file_size_ = size;
  r.buf_.resize(kInitialBuffer);

  r.compressed_ = starts_with_gzip_magic(fd->get());
  r.source_ = make_file_source(path, std::move(fd).value());
  if (r.compressed_) {
    r.source_ = make_gzip_source(path, std::move(r.source_), options.inflater);
    if (options.background_inflate) r.source_ = make_threaded_source(std::move(r.source_));
  } else if (options.background_read) {
    r.source_ = make_threaded_source(std::move(r.source_), 8, size_t{256} << 10, options.on_file_bytes);
  }

  return start(std::move(r));
}

Result<LogReader> LogReader::open_buffer(const std::string& name, std::span<const uint8_t> data,
                                         const ReaderOptions& options) {
  LogReader r;
  r.path_ = name;
  r.options_ = options;
  r.file_size_ = data.size();
  r.buf_.resize(kInitialBuffer);
  r.compressed_ = data.size() >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  r.source_ = make_memory_source(data);
  if (r.compressed_) r.source_ = make_gzip_source(name, std::move(r.source_), options.inflater);
  return start(std::move(r));
}

// Reads and checks the 16-byte header.
Result<LogReader> LogReader::start(LogReader r) {
  const std::string& path = r.path_;
  const bool have = r.fill(kHeaderSize);
  const uint8_t* h = r.buf_.data();
  if (!have) {
    if (r.source_->fault() && r.source_->fault()->kind != ReadEnd::kTruncated)
      return Error{r.source_->fault()->message};
    if (r.buf_len_ == 0) return Error{where(path, 0) + "empty file, not an SSL log"};
    if (looks_like_legacy_v0(h, r.buf_len_) ||
        std::memcmp(h, kMagic.data(), std::min(r.buf_len_, kMagic.size())) != 0) {
      // Fall through to the magic checks below with what we have.
    } else {
      return Error{where(path, r.buf_len_) + "truncated header (" + std::to_string(r.buf_len_) + " of 16 bytes)"};
    }
  }
  if (looks_like_legacy_v0(h, r.buf_len_)) {
    return Error{where(path, 0) +
                 "legacy SSL log format version 0 (Qt-serialised header) is not supported; convert it to version 1 "
                 "with ssl-logtools' logconvert"};
  }
  if (r.buf_len_ < kMagic.size() || std::memcmp(h, kMagic.data(), kMagic.size()) != 0) {
    return Error{where(path, 0) + "not an SSL log file: expected 'SSL_LOG_FILE', found '" +
                 printable(h, std::min(r.buf_len_, kMagic.size())) + "'"};
  }
  r.version_ = get_be32(h + 12);
  if (r.version_ != 1) {
    return Error{where(path, 12) + "unsupported log version " + std::to_string(r.version_) +
                 " (kickscope reads version 1)"};
  }
  r.buf_pos_ = kHeaderSize;
  r.offset_ = kHeaderSize;
  return r;
}

bool LogReader::fill(size_t n) {
  if (buf_len_ - buf_pos_ >= n) return true;
  if (buf_pos_ > 0) {
    std::memmove(buf_.data(), buf_.data() + buf_pos_, buf_len_ - buf_pos_);
    buf_len_ -= buf_pos_;
    buf_pos_ = 0;
  }
  while (buf_len_ < n) {
    if (chunk_pos_ == chunk_.size()) {
      chunk_ = source_->next_chunk();
      chunk_pos_ = 0;
      if (chunk_.empty()) return false;
    }
    // Only the bytes this record needs, so that the next one can be read in place in the chunk; and the buffer
    // grows only as data actually arrives, so a lying size field cannot make us allocate it up front.
    const size_t k = std::min(n - buf_len_, chunk_.size() - chunk_pos_);
    if (buf_len_ + k > buf_.size()) buf_.resize(std::max(buf_len_ + k, std::min(2 * buf_.size(), n)));
    std::memcpy(buf_.data() + buf_len_, chunk_.data() + chunk_pos_, k);
    chunk_pos_ += k;
    buf_len_ += k;
  }
  return true;
}

bool LogReader::fail(ReadEnd end, std::string message) {
  end_ = end;
  error_ = Error{std::move(message)};
  return false;
}

bool LogReader::next(Record& record) {
  if (end_ != ReadEnd::kNotYet) return false;
  if (buf_pos_ == buf_len_ && chunk_.size() - chunk_pos_ >= kRecordHeaderSize) {
    // In place: the whole record lies in the current chunk (a bad size goes the checked way below).
    const uint8_t* h = chunk_.data() + chunk_pos_;
    const int32_t size = get_be32(h + 12);
    if (size >= 0 && size <= options_.max_record_size &&
        chunk_.size() - chunk_pos_ - kRecordHeaderSize >= static_cast<size_t>(size)) {
      record = record_at(h, offset_);
      const size_t total = kRecordHeaderSize + record.payload.size();
      chunk_pos_ += total;
      offset_ += total;
      return true;
    }
  }
  if (!fill(kRecordHeaderSize)) {
    const size_t have = buf_len_ - buf_pos_;
    if (source_->fault()) {
      // A gzip/IO fault: say where the log stream stood as well.
      return fail(source_->fault()->kind, source_->fault()->message);
    }
    if (have == 0) {
      end_ = ReadEnd::kEndOfFile;
      return false;
    }
    return fail(ReadEnd::kTruncated,
                where(path_, offset_) + "truncated record header (" + std::to_string(have) + " of 16 bytes)");
  }
  const int32_t size = get_be32(buf_.data() + buf_pos_ + 12);
  if (size < 0) {
    return fail(ReadEnd::kCorrupt, where(path_, offset_) + "record size " + std::to_string(size) + " is negative");
  }
  if (size > options_.max_record_size) {
    return fail(ReadEnd::kCorrupt, where(path_, offset_) + "record size " + std::to_string(size) +
                                       " exceeds the limit of " + std::to_string(options_.max_record_size) +
                                       " bytes (corrupt size field?)");
  }
  const size_t total = kRecordHeaderSize + static_cast<size_t>(size);
  if (!fill(total)) {
    const size_t have = buf_len_ - buf_pos_ - kRecordHeaderSize;
    if (source_->fault() && source_->fault()->kind != ReadEnd::kTruncated) {
      return fail(source_->fault()->kind, source_->fault()->message);
    }
    std::string msg = where(path_, offset_) + "truncated record: payload has " + std::to_string(have) + " of " +
                      std::to_string(size) + " bytes";
    if (source_->fault()) msg += " (" + source_->fault()->message + ")";
    return fail(ReadEnd::kTruncated, std::move(msg));
  }
  record = record_at(buf_.data() + buf_pos_, offset_);
  buf_pos_ += total;
  offset_ += total;
  return true;
}

uint64_t LogReader::file_offset() const {
  return source_->file_offset();
}

bool LogReader::has_index_trailer() const {
  if (compressed_ || file_size_ < kHeaderSize + kRecordHeaderSize + 15) return false;
  char tail[7];
  if (!source_->pread_exact(file_size_ - 7, tail, 7)) return false;
  return std::memcmp(tail, kIndexMarker.data(), 7) == 0;
}

Result<std::vector<int64_t>> LogReader::read_index() const {
  if (compressed_) return Error{path_ + ": the index cannot be used in a compressed log"};
  if (!has_index_trailer()) return Error{path_ + ": the log has no index (it does not end in 'INDEXED')"};
  uint8_t b[8];
  const uint64_t back_pos = file_size_ - 15;
  if (auto s = source_->pread_exact(back_pos, b, 8); !s) return s.error();
  const int64_t back = get_be64(b);
  if (back < static_cast<int64_t>(kRecordHeaderSize + 15) || static_cast<uint64_t>(back) > file_size_ - kHeaderSize ||
      (back - static_cast<int64_t>(kRecordHeaderSize + 15)) % 8 != 0) {
    return Error{where(path_, back_pos) + "index trailer distance " + std::to_string(back) + " is impossible"};
  }
  const uint64_t start = file_size_ - static_cast<uint64_t>(back);
  uint8_t rh[kRecordHeaderSize];
  if (auto s = source_->pread_exact(start, rh, sizeof rh); !s) return s.error();
  const int32_t type = get_be32(rh + 8);
  const int32_t size = get_be32(rh + 12);
  if (type != kIndex2021 || size != back - static_cast<int64_t>(kRecordHeaderSize)) {
    return Error{where(path_, start) + "index record header does not match the trailer (type " + std::to_string(type) +
                 ", size " + std::to_string(size) + ")"};
  }
  const size_t k = static_cast<size_t>(back - static_cast<int64_t>(kRecordHeaderSize + 15)) / 8;
  std::vector<uint8_t> raw(8 * k);
  if (k > 0) {
    if (auto s = source_->pread_exact(start + kRecordHeaderSize, raw.data(), raw.size()); !s) return s.error();
  }
  std::vector<int64_t> offsets(k);
  for (size_t i = 0; i < k; ++i) {
    offsets[i] = get_be64(raw.data() + 8 * i);
    const int64_t lo = i == 0 ? static_cast<int64_t>(kHeaderSize) - 1 : offsets[i - 1];
    if (offsets[i] <= lo || static_cast<uint64_t>(offsets[i]) >= start) {
      return Error{where(path_, start + kRecordHeaderSize + 8 * i) + "index entry " + std::to_string(i) +
                   " points to offset " + std::to_string(offsets[i]) + ", outside the records or out of order"};
    }
  }
  return offsets;
}

Status LogReader::seek(uint64_t offset) {
  if (!source_->seekable()) return Error{path_ + ": cannot seek in a compressed or non-regular file"};
  if (offset < kHeaderSize || offset > file_size_) {
    return Error{path_ + ": seek offset " + std::to_string(offset) + " is outside the file"};
  }
  if (auto s = source_->seek(offset); !s) return s;
  chunk_ = {};
  chunk_pos_ = 0;
  buf_pos_ = 0;
  buf_len_ = 0;
  offset_ = offset;
  end_ = ReadEnd::kNotYet;
  error_.reset();
  return Ok{};
}

Status LogReader::seek_to_time(int64_t t_ns) {
  auto index = read_index();
  if (!index) return index.error();
  const auto& offs = *index;
  auto time_at = [&](size_t i, int64_t& t) -> Status {
    uint8_t b[8];
    if (auto s = source_->pread_exact(static_cast<uint64_t>(offs[i]), b, 8); !s) return s;
    t = get_be64(b);
    return Ok{};
  };
  size_t lo = 0;
  size_t hi = offs.size();
  while (lo < hi) {
    const size_t mid = lo + (hi - lo) / 2;
    int64_t t = 0;
    if (auto s = time_at(mid, t); !s) return s;
    if (t < t_ns) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  if (lo == offs.size()) {
    // Past the last record: position on the index record itself, which ends the read.
    return seek(file_size_ - static_cast<uint64_t>(16 + 8 * offs.size() + 15));
  }
  return seek(static_cast<uint64_t>(offs[lo]));
}

// ---------------------------------------------------------------------------------------------------------
// Writer

struct LogWriter::Sink {
  gzFile gz = nullptr;                 // zlib, for levels 4-9
  std::unique_ptr<FileSink> threaded;  // on a thread of its own: plain, or ISA-L for levels 1-3
  ~Sink() {
    if (gz != nullptr) gzclose(gz);
  }
};

LogWriter::LogWriter() = default;
LogWriter::LogWriter(LogWriter&&) noexcept = default;
LogWriter& LogWriter::operator=(LogWriter&&) noexcept = default;

LogWriter::~LogWriter() {
  if (sink_ && !finished_) {
    sink_.reset();
    std::remove(temp_path_.c_str());
  }
}

Result<LogWriter> LogWriter::create(const std::string& path, const WriterOptions& options) {
  LogWriter w;
  w.path_ = path;
  w.options_ = options;
  const std::filesystem::path p(path);
  if (p.filename().empty()) return Error{path + ": cannot create: not a file name"};
  w.temp_path_ = (p.parent_path() / ("." + p.filename().string() + ".partial-" + std::to_string(::getpid()))).string();
  w.sink_ = std::make_unique<Sink>();
  if (options.gzip && options.gzip_level > 3) {
    const std::string mode = "wb" + std::to_string(std::min(options.gzip_level, 9));
    w.sink_->gz = gzopen(w.temp_path_.c_str(), mode.c_str());
    if (w.sink_->gz == nullptr) return Error{path + ": cannot create: " + std::strerror(errno)};
    gzbuffer(w.sink_->gz, 1u << 18);
  } else {
    // The bytes are written (and compressed) on a thread of their own: on the caller's thread the write calls
    // took about a seventh of a simulation's time.
    auto sink = FileSink::create(w.temp_path_, options.gzip ? std::max(options.gzip_level, 1) : 0);
    if (!sink) return Error{path + ": cannot create: " + sink.error().message};
    w.sink_->threaded = std::move(*sink);
  }
  uint8_t header[kHeaderSize];
  std::memcpy(header, kMagic.data(), kMagic.size());
  put_be32(header + 12, 1);
  if (auto s = w.put(header, sizeof header); !s) return s.error();
  return w;
}

Status LogWriter::put(const void* data, size_t n) {
  if (n == 0) return Ok{};
  if (sink_->threaded) {
    if (!sink_->threaded->write(data, n)) return Error{path_ + ": write failed: " + sink_->threaded->error()};
  } else if (gzwrite(sink_->gz, data, static_cast<unsigned>(n)) != static_cast<int>(n)) {
    return Error{path_ + ": write failed: " + std::strerror(errno)};
  }
  offset_ += n;
  return Ok{};
}

Status LogWriter::write(int64_t receiver_ns, int32_t type, std::span<const uint8_t> payload) {
  if (finished_ || !sink_) return Error{path_ + ": write after finish"};
  if (payload.size() > static_cast<size_t>(INT32_MAX)) return Error{path_ + ": record payload too large"};
  uint8_t h[kRecordHeaderSize];
  put_be64(h, receiver_ns);
  put_be32(h + 8, type);
  put_be32(h + 12, static_cast<int32_t>(payload.size()));
  if (options_.index) index_.push_back(static_cast<int64_t>(offset_));
  if (auto s = put(h, sizeof h); !s) return s;
  if (auto s = put(payload.data(), payload.size()); !s) return s;
  ++records_;
  return Ok{};
}

Status LogWriter::finish() {
  if (finished_ || !sink_) return Error{path_ + ": finish called twice"};
  if (options_.index) {
    // Spec 1.5: timestamp 0, type 6, size 8K + 15, K offsets, distance back to the record start, "INDEXED".
    const size_t k = index_.size();
    std::vector<uint8_t> rec(kRecordHeaderSize + 8 * k + 15);
    put_be64(rec.data(), 0);
    put_be32(rec.data() + 8, kIndex2021);
    put_be32(rec.data() + 12, static_cast<int32_t>(8 * k + 15));
    for (size_t i = 0; i < k; ++i) put_be64(rec.data() + kRecordHeaderSize + 8 * i, index_[i]);
    put_be64(rec.data() + kRecordHeaderSize + 8 * k, static_cast<int64_t>(rec.size()));
    std::memcpy(rec.data() + kRecordHeaderSize + 8 * k + 8, kIndexMarker.data(), kIndexMarker.size());
    if (auto s = put(rec.data(), rec.size()); !s) return s;
  }
  // No fsync: the writer's files (simulated matches, synthetic logs) are made again from their seed, and waiting
  // for the device took about a tenth of a simulation's wall time.
  bool ok = true;
  if (sink_->threaded) {
    if (!sink_->threaded->finish()) {
      const std::string err = sink_->threaded->error();
      std::remove(temp_path_.c_str());
      sink_.reset();
      return Error{path_ + ": write failed: " + err};
    }
    sink_->threaded.reset();
  } else {
    ok = gzclose(sink_->gz) == Z_OK;
    sink_->gz = nullptr;
  }
  if (!ok) {
    const std::string err = std::strerror(errno);
    std::remove(temp_path_.c_str());
    sink_.reset();
    return Error{path_ + ": write failed: " + err};
  }
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    std::remove(temp_path_.c_str());
    sink_.reset();
    return Error{path_ + ": cannot move the finished file into place: " + err};
  }
  finished_ = true;
  sink_.reset();
  return Ok{};
}

}  // namespace kickscope::ssl_log
