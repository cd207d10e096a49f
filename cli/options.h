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
/// require_database, then opens it; on failure the error is printed and the result is empty (exit kExitUnreadable).
std::optional<analysis::MatchDatabase> open_database(const std::string& path);

}  // namespace kickscope::cli
