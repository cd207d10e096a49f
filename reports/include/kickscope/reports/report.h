// The match report: PNG figures and an offline index.html written from a match database.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "kickscope/core/result.h"

namespace kickscope::reports {

struct ReportOptions {
  std::string db_path;
  std::optional<int64_t> match_id;  ///< one match; all matches of the database when empty
  std::string out_dir;              ///< created when missing
};

struct ReportFiles {
  std::string index_html;           ///< out_dir/index.html
  std::vector<std::string> images;  ///< every PNG written, in the order index.html shows them
  std::vector<std::string> notes;   ///< figures left out and why (e.g. no velocity table)
};

/// Called after each image with (images done, images in total).
using ProgressFn = std::function<void(size_t done, size_t total)>;

/// Reads the database (read-only, by SQL) and writes the figures of every selected match and index.html.
/// Same database, same bytes. Errors: "path: no such database", "path: no match N", "path: sqlite: ...",
/// "out_dir: cannot create: ...", "file: cannot write: a folder of that name is in the way". A file that cannot be
/// written into the folder (disk full, I/O error) is an environment failure: std::runtime_error "file: cannot
/// write ...". Every file is written under a temporary name in out_dir and renamed to its own once all are
/// written, so a report that fails, either way, leaves the previous report's files as they were (and no temporary
/// file).
Result<ReportFiles> write_report(const ReportOptions& options, const ProgressFn& progress = {});

}  // namespace kickscope::reports
