// CsvStream: libcsv's push parser fed from zlib's gzread (which reads plain files as they are).
#include "kickscope/importers/csv_stream.h"

#include <csv.h>
#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <utility>

namespace kickscope::csv {

namespace {

/// Fields longer than this end the file (a CSV line of 100 MB must not be buffered whole, nor echoed in errors).
constexpr size_t kMaxFieldLength = size_t{1} << 20;
constexpr size_t kReadChunkBytes = size_t{1} << 16;

struct GzCloser {
  void operator()(gzFile f) const { gzclose(f); }
};

}  // namespace

struct CsvStream::State {
  std::string path;
  std::unique_ptr<gzFile_s, GzCloser> file;
  csv_parser parser{};
  bool parser_ready = false;
  std::vector<std::string> header;
  std::vector<std::string> row;               // being parsed
  std::deque<std::vector<std::string>> rows;  // parsed, not yet returned
  size_t rows_parsed = 0;                     // rows completed by the parser (header included)
  size_t line = 0;                            // of the row last returned
  bool at_end = false;
  std::optional<std::string> fault;
  std::vector<char> buffer = std::vector<char>(kReadChunkBytes);

  ~State() {
    if (parser_ready) csv_free(&parser);
  }

  static void on_field(void* data, size_t len, void* self) {
    static_cast<State*>(self)->row.emplace_back(static_cast<const char*>(data), len);
  }
  static void on_row(int, void* self) {
    auto* s = static_cast<State*>(self);
    ++s->rows_parsed;
    s->rows.push_back(std::move(s->row));
    s->row.clear();
  }
  std::string where() const { return path + ":" + std::to_string(rows_parsed + 1) + ": "; }

  /// Parses more of the file until a row is ready or the file has ended.
  void fill() {
    while (rows.empty() && !at_end) {
      const int n = gzread(file.get(), buffer.data(), static_cast<unsigned>(buffer.size()));
      if (n < 0) {
        int code = 0;
        const char* msg = gzerror(file.get(), &code);
        fault = where() + (code == Z_ERRNO ? "read error" : "damaged compressed data: " + std::string(msg));
        at_end = true;
        return;
      }
      if (n == 0) {
        csv_fini(&parser, on_field, on_row, this);
        at_end = true;
        return;
      }
      const auto bytes = static_cast<size_t>(n);
      if (csv_parse(&parser, buffer.data(), bytes, on_field, on_row, this) != bytes) {
        fault = where() + csv_strerror(csv_error(&parser));
        at_end = true;
        rows.clear();
        return;
      }
      if (csv_get_buffer_size(&parser) > kMaxFieldLength) {
        fault = where() + "a field is longer than " + std::to_string(kMaxFieldLength) + " bytes";
        at_end = true;
        rows.clear();
        return;
      }
    }
  }
};

CsvStream::CsvStream(std::unique_ptr<State> state) : s_(std::move(state)) {}
CsvStream::CsvStream(CsvStream&&) noexcept = default;
CsvStream& CsvStream::operator=(CsvStream&&) noexcept = default;
CsvStream::~CsvStream() = default;

Result<CsvStream> CsvStream::open(const std::string& path) {
  auto s = std::make_unique<State>();
  s->path = path;
  s->file.reset(gzopen(path.c_str(), "rb"));
  if (!s->file) return Error{path + ":0: cannot open the file"};
  if (csv_init(&s->parser, CSV_APPEND_NULL) != 0) throw std::runtime_error("libcsv: csv_init failed");
  s->parser_ready = true;
  // libcsv grows its field buffer by this many bytes per realloc (default 128: quadratic copying on long fields).
  csv_set_blk_size(&s->parser, kReadChunkBytes);
  s->fill();
  if (s->rows.empty()) {
    if (s->fault) return Error{*s->fault};
    return Error{path + ":1: empty file (no header)"};
  }
  s->header = std::move(s->rows.front());
  s->rows.pop_front();
  s->line = 1;
  return CsvStream(std::move(s));
}

const std::string& CsvStream::path() const {
  return s_->path;
}
const std::vector<std::string>& CsvStream::header() const {
  return s_->header;
}

std::optional<size_t> CsvStream::column(std::string_view name) const {
  const auto it = std::find(s_->header.begin(), s_->header.end(), name);
  if (it == s_->header.end()) return std::nullopt;
  return static_cast<size_t>(it - s_->header.begin());
}

bool CsvStream::next(std::vector<std::string>& fields) {
  for (;;) {
    s_->fill();
    if (s_->rows.empty()) return false;
    fields = std::move(s_->rows.front());
    s_->rows.pop_front();
    ++s_->line;
    if (!(fields.size() == 1 && fields[0].empty())) return true;
  }
}

size_t CsvStream::line() const {
  return s_->line;
}
const std::optional<std::string>& CsvStream::fault() const {
  return s_->fault;
}

std::optional<double> parse_number(std::string_view text) {
  double v = 0.0;
  const char* b = text.data();
  const char* e = text.data() + text.size();
  while (b < e && *b == ' ') ++b;
  const auto r = std::from_chars(b, e, v);
  if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string shown(std::string_view v) {
  if (v.size() <= 40) return std::string(v);
  return std::string(v.substr(0, 40)) + "... (" + std::to_string(v.size()) + " bytes)";
}

}  // namespace kickscope::csv
