// Entry point of the `kickscope` command: dispatches to a subcommand and catches environment failures once.
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>

#include "commands.h"
#include "kickscope/platform/trace.h"

namespace {

struct Subcommand {
  std::string_view name;
  int (*run)(const kickscope::cli::Args&);
  std::string_view summary;
};

constexpr Subcommand kSubcommands[] = {
    {"demo", kickscope::cli::cmd_demo, "simulate a short match, analyse it and write the report into out/demo/"},
    {"sim", kickscope::cli::cmd_sim, "simulate a match and write it as an SSL log with ground truth"},
    {"info", kickscope::cli::cmd_info, "summarise SSL log files (records, cameras, teams, score, events)"},
    {"import", kickscope::cli::cmd_import, "decode and analyse logs into the match database"},
    {"analyze", kickscope::cli::cmd_analyze, "print the summary tables of matches in the database"},
    {"report", kickscope::cli::cmd_report, "PNG images and index.html for the matches in the database"},
    {"export", kickscope::cli::cmd_export, "export a database table as CSV or JSON"},
    {"regress", kickscope::cli::cmd_regress,
     "replay stored controller runs in the simulator and compare them with their baselines"},
    {"velocity", kickscope::cli::cmd_velocity, "velocity tracking per robot and axis (commanded vs measured)"},
    {"camera", kickscope::cli::cmd_camera, "render what one robot's own camera sees over a log (PNG frames + truth)"},
    {"localization", kickscope::cli::cmd_localization,
     "accuracy of the robots' own pose estimates against the truth or vision"},
    {"mcl", kickscope::cli::cmd_mcl,
     "Monte Carlo localisation (particle filter, wall map, camera pseudo scan) run in the simulator"},
    {"rcj-sim", kickscope::cli::cmd_rcj_sim, "simulate a RoboCupJunior 2 v 2 match running the robot firmware"},
    {"vision", kickscope::cli::cmd_vision, "colour-beacon detection (HSV) or wall pseudo scan on camera images"},
};

void print_usage(std::FILE* out) {
  std::fprintf(out, "usage: kickscope <command> [options]\n\ncommands:\n");
  for (const auto& c : kSubcommands) {
    std::fprintf(out, "  %-12.*s %.*s\n", static_cast<int>(c.name.size()), c.name.data(),
                 static_cast<int>(c.summary.size()), c.summary.data());
  }
  std::fprintf(out, "\nRun 'kickscope <command> --help' for the options of a command.\n");
}

/// Runs a subcommand; an exception is an environment failure (disk full, out of memory), reported once here.
int run_guarded(int (*run)(const kickscope::cli::Args&), const char* program, const kickscope::cli::Args& args) {
  try {
    return run(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kickscope %s: %s\n", program, e.what());
    return kickscope::cli::kExitFailure;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    print_usage(stderr);
    return kickscope::cli::kExitUsage;
  }
  const std::string_view name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    print_usage(stdout);
    return kickscope::cli::kExitOk;
  }
  if (name == "--version") {
    std::printf("kickscope %s\n", KICKSCOPE_VERSION);
    return kickscope::cli::kExitOk;
  }
  const char* const program = argv[1];
  const kickscope::cli::Args args(argv + 2, argv + argc);
  for (const auto& c : kSubcommands) {
    if (c.name != name) continue;
    kickscope::trace("main");
    const int rc = run_guarded(c.run, program, args);
    kickscope::trace("command done");
    return rc;
  }
  std::fprintf(stderr, "kickscope: unknown command '%s'\n\n", argv[1]);
  print_usage(stderr);
  return kickscope::cli::kExitUsage;
}
