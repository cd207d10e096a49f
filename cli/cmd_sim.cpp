// `kickscope sim`: simulate a match and write the SSL log plus its ground-truth file. The field decides the
// simulator: SSL Division A or B here, RoboCupJunior in cmd_rcj_sim.cpp (which also serves `kickscope rcj-sim`).
#include <boost/program_options.hpp>
#include <cstdio>
#include <optional>
#include <string>

#include "commands.h"
#include "kickscope/core/field.h"
#include "kickscope/core/units.h"
#include "kickscope/sim/match.h"
#include "options.h"

namespace kickscope::cli {

namespace {

/// The field named by a `sim` command line's --field (any spelling parse_field_name takes), or nothing for "ssl"
/// and no --field (the division then comes from --division). Read before the options are parsed, because the
/// field decides whose options apply; a malformed --field is left to that parse to report.
Result<std::optional<FieldKind>> sim_field(const Args& args) {
  namespace po = boost::program_options;
  std::string name = "ssl";
  po::options_description field_only;
  field_only.add_options()("field", po::value<std::string>(&name));
  try {
    po::variables_map vm;
    po::store(po::command_line_parser(args).options(field_only).allow_unregistered().run(), vm);
    po::notify(vm);
  } catch (const po::error&) {
    return std::optional<FieldKind>();
  }
  if (name == "ssl") return std::optional<FieldKind>();
  auto kind = parse_field_name(name);
  if (!kind) return Error{"--field: " + kind.error().message};
  return std::optional<FieldKind>(*kind);
}

}  // namespace

int cmd_sim(const Args& args) {
  namespace po = boost::program_options;
  const auto named = sim_field(args);
  if (!named) {
    std::fprintf(stderr, "kickscope sim: %s\n", named.error().message.c_str());
    return kExitUsage;
  }
  if (*named == FieldKind::kRoboCupJunior) return run_rcj_sim("sim", args);
  std::string field = "ssl";
  sim::SimConfig c;
  std::string division = "B";
  double noise_mm = 1e3 * c.noise.position_sigma_m;
  double noise_deg = kDegPerRad * c.noise.orientation_sigma_rad;
  double link_latency_ms = 0.0, link_jitter_ms = 0.0;
  po::options_description opts("kickscope sim --out FILE.log[.gz] [options]");
  opts.add_options()("help,h", "show this help")(
      "field", po::value<std::string>(&field)->default_value("ssl"),
      "ssl-div-a (12 x 9 m, 4 cameras), ssl-div-b (9 x 6 m, 2 cameras) or rcj (a RoboCupJunior 2 v 2 match, options: "
      "kickscope rcj-sim --help); older spellings: A or diva, B or divb, and ssl for the division of --division")(
      "division", po::value<std::string>(&division)->default_value("B"),
      "A or B: the SSL division when --field names none")(
      "players", po::value<int>(&c.players_per_team)->default_value(c.players_per_team), "robots per team, 1..11")(
      "seed", po::value<uint64_t>(&c.seed)->default_value(c.seed), "random seed (same seed, same bytes)")(
      "duration", po::value<double>(&c.duration_s)->default_value(c.duration_s, "600"),
      "playing time of both halves in seconds")("out", po::value<std::string>(&c.out_path),
                                                "output log; .gz compresses; truth goes to <name>.truth.jsonl")(
      "tracker", po::bool_switch(&c.tracker), "also write tracker packets (type 5)")(
      "telemetry-hz", po::value<double>(&c.telemetry_hz)->default_value(c.telemetry_hz, "100"),
      "robot telemetry records (type 10100) per second; 0 for none, as in the league's official logs")(
      "noise-mm", po::value<double>(&noise_mm)->default_value(noise_mm, "3"), "vision position noise (sigma, mm)")(
      "noise-deg", po::value<double>(&noise_deg)->default_value(noise_deg, "2"),
      "vision orientation noise (sigma, deg)")(
      "miss-rate", po::value<double>(&c.noise.miss_rate)->default_value(c.noise.miss_rate, "0.03"),
      "probability that a camera misses an object in a frame")(
      "yellow-name", po::value<std::string>(&c.yellow_name)->default_value(c.yellow_name), "yellow team name")(
      "blue-name", po::value<std::string>(&c.blue_name)->default_value(c.blue_name), "blue team name")(
      "link-latency-ms", po::value<double>(&link_latency_ms)->default_value(0.0, "0"),
      "command link delay from the team AI to its robots (ms; telemetry records the command as sent)")(
      "link-jitter-ms", po::value<double>(&link_jitter_ms)->default_value(0.0, "0"),
      "extra link delay, uniform between 0 and this (ms)")("link-loss",
                                                           po::value<double>(&c.link_loss)->default_value(0.0, "0"),
                                                           "probability that a command is lost on the link");
  po::variables_map vm;
  if (auto rc = parse_options("sim", args, opts, vm)) return *rc;
  if (*named) {
    const std::string named_division = *named == FieldKind::kSslDivisionA ? "A" : "B";
    if (!vm["division"].defaulted() && division != named_division) {
      std::fprintf(stderr, "kickscope sim: --field %s and --division %s name different divisions\n", field.c_str(),
                   division.c_str());
      return kExitUsage;
    }
    division = named_division;
  }
  if (division.size() != 1) {
    std::fprintf(stderr, "kickscope sim: division: must be A or B, got '%s'\n", division.c_str());
    return kExitUsage;
  }
  c.division = division[0];
  // Only options given on the command line replace the library defaults (keeps runs identical to run_match).
  if (!vm["noise-mm"].defaulted()) c.noise.position_sigma_m = 1e-3 * noise_mm;
  if (!vm["noise-deg"].defaulted()) c.noise.orientation_sigma_rad = deg_to_rad(noise_deg);
  c.link_latency_s = 1e-3 * link_latency_ms;
  c.link_jitter_s = 1e-3 * link_jitter_ms;
  if (Status s = sim::validate(c); !s.ok()) {
    std::fprintf(stderr, "kickscope sim: %s\n", s.error().message.c_str());
    return kExitUsage;
  }
  auto r = sim::run_match(c);
  if (!r.ok()) {
    // The configuration was valid: what remains is the environment (output not writable, disk full).
    std::fprintf(stderr, "kickscope sim: %s\n", r.error().message.c_str());
    return kExitFailure;
  }
  const sim::TruthCounts& k = r->counts;
  std::printf(
      "Simulated %.0f s of play (Division %c, %d v %d, seed %llu): %s %u - %u %s. %u kicks, %u passes (%u "
      "completed, %u to an offside receiver), %u interceptions, %u steals, %u shots (%u on target), %u goals, "
      "ball out of play %u times. Wrote %s (%llu records, %.1f MB uncompressed, %.0f s of log) and %s.\n",
      c.duration_s, c.division, c.players_per_team, c.players_per_team, static_cast<unsigned long long>(c.seed),
      c.yellow_name.c_str(), r->yellow_score, r->blue_score, c.blue_name.c_str(), k.kicks, k.passes, k.passes_completed,
      k.offside_passes, k.interceptions, k.steals, k.shots, k.shots_on_target, k.goals, k.ball_outs,
      r->log_path.c_str(), static_cast<unsigned long long>(r->records), 1e-6 * static_cast<double>(r->log_bytes),
      r->simulated_s, r->truth_path.c_str());
  return kExitOk;
}

}  // namespace kickscope::cli
