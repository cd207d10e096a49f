// `kickscope export`: one table of the match database as CSV or JSON, every column by its stored name.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "kickscope/core/result.h"

namespace kickscope::reports {

enum class ExportFormat { kCsv, kJson };

/// "csv" / "json"; "format: unknown 'x' (csv, json)" otherwise.
Result<ExportFormat> parse_export_format(std::string_view text);

/// The tables `kickscope export --table` accepts.
inline constexpr std::string_view kExportTables[] = {"shots",         "passes",  "possessions",
                                                     "attack_starts", "offside", "velocity"};

/// Rows of `table` (one of kExportTables), of one match or all, in match and event order. CSV: a header row,
/// RFC 4180 quoting, NULL as an empty field. JSON: an array of objects, NULL as null, numbers as stored.
/// "velocity" exports the velocity-tracking table: `velocity` or `velocity_tracking` (the velocity analysis'
/// per-robot, per-axis metrics), else the single `velocity_*` table without "sample" in its name, else the only
/// `velocity_*` table. Errors: "table: unknown 'x' (shots, ...)",
/// "path: no such database", "path: no velocity table (run the velocity analysis first)", "path: sqlite: ...".
Result<std::string> export_table(const std::string& db_path, std::string_view table, ExportFormat format,
                                 std::optional<int64_t> match_id = std::nullopt);

}  // namespace kickscope::reports
