// Exports one table of the match database as CSV or JSON (see export.h).
#include "kickscope/reports/export.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "match_data.h"

namespace kickscope::reports {
namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

/// The row order of each exportable table: match, then the event index.
std::string order_of(const std::vector<std::string>& cols) {
  std::string order;
  for (const char* c : {"match_id", "shot_idx", "pass_idx", "possession_idx", "team", "robot_id", "axis", "t_s"}) {
    if (std::find(cols.begin(), cols.end(), c) != cols.end()) order += std::string(order.empty() ? "" : ", ") + c;
  }
  return order.empty() ? "rowid" : order;
}

Result<std::string> velocity_table(const analysis::Connection& db) {
  for (const char* preferred : {"velocity", "velocity_tracking"}) {
    if (db.has_table(preferred)) return std::string(preferred);
  }
  const auto all = db.tables_with_prefix("velocity_");
  std::vector<std::string> summaries;
  for (const auto& t : all) {
    if (t.find("sample") == std::string::npos) summaries.push_back(t);
  }
  if (summaries.size() == 1) return summaries.front();
  if (all.size() == 1) return all.front();
  if (all.empty()) return Error{db.path() + ": no velocity table (run the velocity analysis first)"};
  std::string names;
  for (const auto& t : all) names += (names.empty() ? "" : ", ") + t;
  return Error{db.path() + ": several velocity tables (" + names + "); cannot tell which to export"};
}

}  // namespace

Result<ExportFormat> parse_export_format(std::string_view text) {
  if (text == "csv") return ExportFormat::kCsv;
  if (text == "json") return ExportFormat::kJson;
  return Error{"format: unknown '" + std::string(text) + "' (csv, json)"};
}

Result<std::string> export_table(const std::string& db_path, std::string_view table, ExportFormat format,
                                 std::optional<int64_t> match_id) {
  if (std::find(std::begin(kExportTables), std::end(kExportTables), table) == std::end(kExportTables)) {
    std::string names;
    for (auto t : kExportTables) names += (names.empty() ? "" : ", ") + std::string(t);
    return Error{"table: unknown '" + std::string(table) + "' (" + names + ")"};
  }
  auto db = detail::open_database(db_path);
  if (!db) return db.error();
  std::string name(table);
  if (table == "velocity") {
    auto v = velocity_table(*db);
    if (!v) return v.error();
    name = *v;
  }
  const auto cols = db->columns(name);
  if (cols.empty()) return Error{db_path + ": table " + name + " is missing"};
  const bool has_match = std::find(cols.begin(), cols.end(), "match_id") != cols.end();
  std::string sql = "SELECT * FROM " + name;
  if (match_id && has_match) sql += " WHERE match_id = " + std::to_string(*match_id);
  sql += " ORDER BY " + order_of(cols);
  auto q = db->prepare(sql);
  if (!q) return q.error();

  std::string out;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  const int n = q->column_count();
  if (format == ExportFormat::kCsv) {
    for (int i = 0; i < n; ++i) out += (i ? "," : "") + csv_field(q->column_name(i));
    out += "\n";
  }
  while (q->next()) {
    if (format == ExportFormat::kCsv) {
      for (int i = 0; i < n; ++i) {
        if (i) out += ",";
        if (q->is_null(i)) continue;
        if (q->type(i) == analysis::ColumnType::kReal) {
          out += nlohmann::json(q->real(i)).dump();  // shortest text that reads back to the same double
        } else {
          out += csv_field(q->text(i));
        }
      }
      out += "\n";
    } else {
      nlohmann::ordered_json row = nlohmann::ordered_json::object();
      for (int i = 0; i < n; ++i) {
        const std::string key = q->column_name(i);
        switch (q->type(i)) {
          case analysis::ColumnType::kNull:
            row[key] = nullptr;
            break;
          case analysis::ColumnType::kInteger:
            row[key] = q->integer(i);
            break;
          case analysis::ColumnType::kReal:
            row[key] = q->real(i);
            break;
          default:
            row[key] = q->text(i);
        }
      }
      rows.push_back(std::move(row));
    }
  }
  if (!q->status()) return q->status().error();
  if (format == ExportFormat::kJson)
    out = rows.dump(1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
  return out;
}

}  // namespace kickscope::reports
