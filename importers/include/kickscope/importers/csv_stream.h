// A CSV file read row by row, plain or gzip-compressed (told by its content), with its header: memory stays
// bounded by the longest row whatever the file's size.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kickscope/core/result.h"

namespace kickscope::csv {

class CsvStream {
 public:
  /// Opens `path` and reads its header (the first line). Errors: "path:0: cannot open ...", "path:1: empty file".
  static Result<CsvStream> open(const std::string& path);
  CsvStream(CsvStream&&) noexcept;
  CsvStream& operator=(CsvStream&&) noexcept;
  ~CsvStream();

  const std::string& path() const;
  const std::vector<std::string>& header() const;
  /// The index of the column named `name`, if the header has it.
  std::optional<size_t> column(std::string_view name) const;

  /// The next data row (blank lines skipped). False at the end of the file, or after a fault that ends it: then
  /// fault() says "path:line: what" (a read error, damaged compression, a malformed or outsized field).
  bool next(std::vector<std::string>& fields);
  /// The line of the row last returned by next() (the header is line 1; a row spans one line).
  size_t line() const;
  const std::optional<std::string>& fault() const;

 private:
  struct State;
  explicit CsvStream(std::unique_ptr<State> state);
  std::unique_ptr<State> s_;
};

/// `text` as a number, or nullopt unless all of it is one finite number (leading spaces allowed).
std::optional<double> parse_number(std::string_view text);
/// A value as shown in an error message: at most 40 characters, with the full length when cut.
std::string shown(std::string_view value);

}  // namespace kickscope::csv
