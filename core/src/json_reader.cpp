// Strict reading of JSON input files (see json_reader.h).
#include "kickscope/core/json_reader.h"

#include <cmath>

namespace kickscope::json {

Result<Json> parse(std::string_view text, const std::string& path, std::string_view kind, bool allow_comments) {
  try {
    return Json::parse(text, nullptr, true, allow_comments);
  } catch (const Json::parse_error& e) {
    // nlohmann's what() is "[json.exception.parse_error.101] parse error at line L, column C: ..."
    const std::string what = e.what();
    const auto at = what.find("parse error");
    // e.byte counts the bytes read including the offending one: byte - 1 is its offset (file size at the end).
    return Error{path + ":" + std::to_string(e.byte > 0 ? e.byte - 1 : 0) + ": not a JSON " + std::string(kind) + " (" +
                 (at == std::string::npos ? what : what.substr(at)) + ")"};
  }
}

Error to_error(const std::string& path, const ContentError& e) {
  return Error{path + ": " + (e.where.empty() ? "" : e.where + ": ") + e.what};
}

ObjectReader::ObjectReader(const Json& j, std::string where) : j_(j), where_(std::move(where)) {
  if (!j_.is_object()) throw ContentError{where_, "expected an object"};
}

const Json* ObjectReader::find(const std::string& key) {
  seen_.insert(key);
  const auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

std::string ObjectReader::key_path(const std::string& key) const {
  return where_.empty() ? key : where_ + "." + key;
}

void ObjectReader::fail(const std::string& key, std::string what) const {
  throw ContentError{key_path(key), std::move(what)};
}

void ObjectReader::number(const std::string& key, double& out) {
  if (const Json* v = find(key)) out = as_number(*v, key_path(key));
}

void ObjectReader::number(const std::string& key, float& out) {
  if (const Json* v = find(key)) out = static_cast<float>(as_number(*v, key_path(key)));
}

void ObjectReader::integer(const std::string& key, int& out, int lo, int hi) {
  if (const Json* v = find(key)) {
    if (!v->is_number_integer() || v->get<long long>() < lo || v->get<long long>() > hi) {
      fail(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    out = v->get<int>();
  }
}

void ObjectReader::boolean(const std::string& key, bool& out) {
  if (const Json* v = find(key)) {
    if (!v->is_boolean()) fail(key, "expected true or false");
    out = v->get<bool>();
  }
}

void ObjectReader::string(const std::string& key, std::string& out) {
  if (const Json* v = find(key)) {
    if (!v->is_string()) fail(key, "expected a string");
    out = v->get<std::string>();
  }
}

void ObjectReader::vec2(const std::string& key, Vec2& out) {
  if (const Json* v = find(key)) out = as_vec2(*v, key_path(key));
}

void ObjectReader::finish() const {
  for (auto it = j_.begin(); it != j_.end(); ++it) {
    if (!seen_.count(it.key())) throw ContentError{key_path(it.key()), "unknown key"};
  }
}

double ObjectReader::as_number(const Json& v, const std::string& where) {
  if (!v.is_number()) throw ContentError{where, "expected a number"};
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw ContentError{where, "expected a finite number"};
  return d;
}

Vec2 ObjectReader::as_vec2(const Json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 2) throw ContentError{where, "expected [x, y]"};
  return {as_number(v[0], where + "[0]"), as_number(v[1], where + "[1]")};
}

}  // namespace kickscope::json
