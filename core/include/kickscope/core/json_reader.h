// Strict reading of kickscope's JSON input files (the analysis configuration, the regression run manifests): one
// parse entry point and one object reader with one error format. A syntax error reads "path:offset: not a JSON
// <kind> (parse error at line L, column C: ...)"; a content error "path: key.path: what" ("path: what" for the
// document itself), e.g. "run.json: controller.pid_xy.kpp: unknown key".
#pragma once

#include <set>
#include <string>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

#include "kickscope/core/field.h"
#include "kickscope/core/result.h"

namespace kickscope::json {

/// Objects keep their file order, so "unknown key" names the first one in the file.
using Json = nlohmann::ordered_json;

/// A content error at `where` (a key path such as "controller.pid_xy.kp" or "metrics[2].name"; empty for the
/// document itself). Thrown by ObjectReader and by a document reader's own checks inside read_document, which
/// turns it into an Error: it never leaves a read_document call.
struct ContentError {
  std::string where;
  std::string what;
};

/// Parses `text`, the contents of `path`; `kind` names the file in the syntax error ("run file"). With
/// `allow_comments`, // and /* */ comments are skipped.
Result<Json> parse(std::string_view text, const std::string& path, std::string_view kind, bool allow_comments = false);

/// The Error of a content error in the file at `path`.
Error to_error(const std::string& path, const ContentError& e);

/// Parses `text` and hands the document to `read` (a callable taking const Json& and returning Result<T>); a
/// ContentError thrown by `read` becomes to_error(path, ...).
template <class Read>
auto read_document(std::string_view text, const std::string& path, std::string_view kind, Read&& read,
                   bool allow_comments = false) -> decltype(read(std::declval<const Json&>())) {
  auto document = parse(text, path, kind, allow_comments);
  if (!document) return document.error();
  try {
    return read(*document);
  } catch (const ContentError& e) {
    return to_error(path, e);
  }
}

/// Strict reader of one JSON object: every key must be read (or found) before finish(), so a misspelt key is an
/// error, not a silent default. Absent keys leave their target unchanged. Throws ContentError.
class ObjectReader {
 public:
  /// `where`: the object's key path ("" for the document).
  ObjectReader(const Json& j, std::string where);
  ObjectReader(const ObjectReader&) = delete;
  ObjectReader& operator=(const ObjectReader&) = delete;

  /// The value of `key` (marked as read), or nullptr when absent.
  const Json* find(const std::string& key);
  /// "where.key" (or "key" at the top): the path an error about `key` names.
  std::string key_path(const std::string& key) const;
  /// Throws ContentError{key_path(key), what}.
  [[noreturn]] void fail(const std::string& key, std::string what) const;

  void number(const std::string& key, double& out);  ///< "expected a number", "expected a finite number"
  void number(const std::string& key, float& out);
  void integer(const std::string& key, int& out, int lo, int hi);  ///< "expected an integer in [lo, hi]"
  void boolean(const std::string& key, bool& out);                 ///< "expected true or false"
  void string(const std::string& key, std::string& out);           ///< "expected a string"
  void vec2(const std::string& key, Vec2& out);                    ///< "expected [x, y]"
  /// "unknown key" for the first key of the object (in file order) that was never read or found.
  void finish() const;

  static double as_number(const Json& v, const std::string& where);
  static Vec2 as_vec2(const Json& v, const std::string& where);

 private:
  const Json& j_;
  std::string where_;
  std::set<std::string> seen_;
};

}  // namespace kickscope::json
