// Command-line parsing shared by the subcommands (Boost.Program_options).
#pragma once

#include <boost/program_options.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "commands.h"

namespace kickscope::cli {

/// Parses `args` into `vm` with `options` (plus `positional`). Returns an exit code when the command should stop
/// here: kExitUsage after printing "kickscope <command>: <error>" to stderr, or kExitOk after printing the help
/// (`visible`, default `options`) for --help. `options` must define "help".
std::optional<int> parse_options(std::string_view command, const Args& args,
                                 const boost::program_options::options_description& options,
                                 boost::program_options::variables_map& vm,
                                 const boost::program_options::positional_options_description* positional = nullptr,
                                 const boost::program_options::options_description* visible = nullptr);

/// For commands that read a match database: prints "path: no such database" and gives kExitUnreadable unless
/// `path` is a regular file.
std::optional<int> require_database(const std::string& path);
/// require_database, then opens it for reading (checked: see analysis::MatchDatabase::open); on failure the error
/// is printed and the result is empty (exit kExitUnreadable).
std::optional<analysis::MatchDatabase> open_database(const std::string& path);
/// For commands whose database is read by the reports library: the same checks as open_database (the connection
/// is closed again). Returns an exit code (kExitUnreadable, the error printed) when the command should stop.
std::optional<int> check_database(const std::string& path);
/// The exit code of a command whose read or write of the database at `path` failed (its error already printed):
/// kExitUnreadable when the file itself turns out damaged (SQLite meets a damaged page only when a query reads
/// it), else `otherwise`.
int database_failure(const std::string& path, int otherwise);

}  // namespace kickscope::cli
