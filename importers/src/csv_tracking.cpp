// CSV tracking import with libcsv: header-mapped columns, per-row validation with file:line errors, and
// merging of ball and robot rows into detection frames.
#include "kickscope/importers/csv_tracking.h"

#include "kickscope/importers/csv_stream.h"

#include <csv.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>

namespace kickscope::csv {

namespace {

/// Fields longer than this are refused (a CSV line of 100 MB must not be buffered whole, nor echoed in errors).
constexpr size_t kMaxFieldBytes = size_t{1} << 20;

/// All rows of a CSV file as strings; the first row is the header. Row r is line r + 1 (no embedded newlines).
struct Table {
  std::vector<std::vector<std::string>> rows;
};

struct ParseState {
  Table* table;
  std::vector<std::string> row;
};

void on_field(void* data, size_t len, void* state) {
  auto* s = static_cast<ParseState*>(state);
  s->row.emplace_back(static_cast<const char*>(data), len);
}

void on_row(int, void* state) {
  auto* s = static_cast<ParseState*>(state);
  s->table->rows.push_back(std::move(s->row));
  s->row.clear();
}

Result<Table> read_table(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return Error{path + ":0: cannot open the file"};
  csv_parser parser;
  if (csv_init(&parser, CSV_APPEND_NULL) != 0) throw std::runtime_error("libcsv: csv_init failed");
  // libcsv grows its field buffer by this many bytes per realloc (default 128: quadratic copying on long fields).
  csv_set_blk_size(&parser, size_t{1} << 16);
  std::unique_ptr<csv_parser, void (*)(csv_parser*)> guard(&parser, &csv_free);
  Table table;
  ParseState state{&table, {}};
  char buf[1 << 16];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) {
    if (csv_parse(&parser, buf, n, on_field, on_row, &state) != n) {
      return Error{path + ":" + std::to_string(table.rows.size() + 1) + ": " + csv_strerror(csv_error(&parser))};
    }
    if (csv_get_buffer_size(&parser) > kMaxFieldBytes) {
      return Error{path + ":" + std::to_string(table.rows.size() + 1) + ": a field is longer than " +
                   std::to_string(kMaxFieldBytes) + " bytes"};
    }
  }
  if (std::ferror(f.get())) return Error{path + ":" + std::to_string(table.rows.size() + 1) + ": read error"};
  csv_fini(&parser, on_field, on_row, &state);
  if (table.rows.empty()) return Error{path + ":1: empty file (no header)"};
  return table;
}

/// Column indices from the header; -1 for columns not asked for.
struct Index {
  int time = -1, x = -1, y = -1, team = -1, id = -1, orientation = -1, confidence = -1, camera = -1;
};

Result<Index> index_columns(const std::string& path, const std::vector<std::string>& header, const CsvColumns& c,
                            bool robots) {
  Index ix;
  auto find = [&](const std::string& name, int& out, bool required) -> Status {
    if (name.empty()) {
      if (required) return Error{path + ":1: the column mapping names no column for a required field"};
      return Ok{};
    }
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      if (required) return Error{path + ":1: no column '" + name + "'"};
      return Ok{};
    }
    out = static_cast<int>(it - header.begin());
    return Ok{};
  };
  for (auto [name, out, required] : {std::tuple<const std::string&, int&, bool>{c.time, ix.time, true},
                                     {c.x, ix.x, true},
                                     {c.y, ix.y, true},
                                     {c.team, ix.team, robots},
                                     {c.id, ix.id, robots},
                                     {c.orientation, ix.orientation, false},
                                     {c.confidence, ix.confidence, !c.confidence.empty()},
                                     {c.camera, ix.camera, !c.camera.empty()}}) {
    if (!robots && (&out == &ix.team || &out == &ix.id || &out == &ix.orientation)) continue;
    Status s = find(name, out, required);
    if (!s) return s.error();
  }
  return ix;
}

/// One parsed row, before grouping.
struct Row {
  double t_s;
  uint32_t camera;
  std::optional<BallDetection> ball;
  std::optional<RobotDetection> robot;
  size_t order;
};

Status read_rows(const std::string& path, const CsvColumns& cols, bool robots, const CsvOptions& o,
                 std::vector<Row>& out) {
  auto table = read_table(path);
  if (!table) return table.error();
  auto ix = index_columns(path, table->rows.front(), cols, robots);
  if (!ix) return ix.error();
  const size_t width = table->rows.front().size();
  for (size_t r = 1; r < table->rows.size(); ++r) {
    const auto& row = table->rows[r];
    const std::string where = path + ":" + std::to_string(r + 1) + ": ";
    if (row.size() == 1 && row[0].empty()) continue;  // blank line
    if (row.size() != width) {
      return Error{where + "expected " + std::to_string(width) + " fields, found " + std::to_string(row.size())};
    }
    auto number = [&](int col, const std::string& name) -> Result<double> {
      auto v = parse_number(row[static_cast<size_t>(col)]);
      if (!v)
        return Error{where + "column '" + name + "': not a number: '" + shown(row[static_cast<size_t>(col)]) + "'"};
      return *v;
    };
    auto t = number(ix->time, cols.time);
    if (!t) return t.error();
    auto x = number(ix->x, cols.x);
    if (!x) return x.error();
    auto y = number(ix->y, cols.y);
    if (!y) return y.error();
    Row out_row{*t * o.time_to_s, 0, std::nullopt, std::nullopt, out.size()};
    double confidence = 1.0;
    if (ix->confidence >= 0) {
      auto c = number(ix->confidence, cols.confidence);
      if (!c) return c.error();
      if (*c < 0.0 || *c > 1.0) return Error{where + "column '" + cols.confidence + "': not within 0..1"};
      confidence = *c;
    }
    if (ix->camera >= 0) {
      auto c = number(ix->camera, cols.camera);
      if (!c) return c.error();
      if (*c < 0 || *c != std::floor(*c)) return Error{where + "column '" + cols.camera + "': not a camera number"};
      out_row.camera = static_cast<uint32_t>(*c);
    }
    const Vec2 pos(*x * o.length_to_m, *y * o.length_to_m);
    if (!robots) {
      BallDetection b;
      b.confidence = confidence;
      b.pos_m = pos;
      out_row.ball = b;
    } else {
      RobotDetection d;
      const std::string& team = row[static_cast<size_t>(ix->team)];
      if (team == o.yellow_label) {
        d.team = TeamColor::kYellow;
      } else if (team == o.blue_label) {
        d.team = TeamColor::kBlue;
      } else {
        return Error{where + "column '" + cols.team + "': unknown team '" + shown(team) + "' (expected '" +
                     o.yellow_label + "' or '" + o.blue_label + "')"};
      }
      auto id = number(ix->id, cols.id);
      if (!id) return id.error();
      if (*id < 0 || *id != std::floor(*id) || *id > 1e6) {
        return Error{where + "column '" + cols.id + "': not a robot id: '" + shown(row[static_cast<size_t>(ix->id)]) +
                     "'"};
      }
      d.id = static_cast<uint32_t>(*id);
      d.confidence = confidence;
      d.pos_m = pos;
      if (ix->orientation >= 0 && !row[static_cast<size_t>(ix->orientation)].empty()) {
        auto w = number(ix->orientation, cols.orientation);
        if (!w) return w.error();
        d.orientation_rad = *w;
      }
      out_row.robot = d;
    }
    out.push_back(std::move(out_row));
  }
  return Ok{};
}

}  // namespace

Result<std::vector<DetectionFrame>> read_tracking_csv(const std::string& ball_path, const std::string& robots_path,
                                                      const CsvOptions& options) {
  std::vector<Row> rows;
  Status s = read_rows(ball_path, options.ball, false, options, rows);
  if (!s) return s.error();
  if (!robots_path.empty()) {
    s = read_rows(robots_path, options.robots, true, options, rows);
    if (!s) return s.error();
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const Row& a, const Row& b) { return a.t_s != b.t_s ? a.t_s < b.t_s : a.camera < b.camera; });
  std::vector<DetectionFrame> frames;
  for (const auto& r : rows) {
    if (frames.empty() || frames.back().t_capture_s != r.t_s || frames.back().camera_id != r.camera) {
      DetectionFrame f;
      f.camera_id = r.camera;
      f.frame_number = static_cast<uint32_t>(frames.size());
      f.t_capture_s = r.t_s;
      f.t_sent_s = r.t_s;
      frames.push_back(std::move(f));
    }
    if (r.ball) frames.back().balls.push_back(*r.ball);
    if (r.robot) frames.back().robots.push_back(*r.robot);
  }
  return frames;
}

}  // namespace kickscope::csv
