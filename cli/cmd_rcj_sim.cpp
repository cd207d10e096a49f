// `kickscope rcj-sim` and `kickscope sim --field rcj`: simulate a RoboCupJunior 2 v 2 match running the robots'
// firmware; writes the SSL log and its ground-truth file.
#include <boost/program_options.hpp>
#include <cstdio>
#include <string>

#include "commands.h"
#include "kickscope/core/field.h"
#include "kickscope/sim/rcj_match.h"
#include "options.h"

namespace kickscope::cli {

int run_rcj_sim(std::string_view command, const Args& args) {
  namespace po = boost::program_options;
  const std::string name(command);
  sim::RcjSimConfig c;
  double noise_mm = 1e3 * c.vision.position_sigma_m;
  std::string field = "rcj";
  po::options_description opts("kickscope " + name + " --out FILE.log[.gz] [options]");
  opts.add_options()("help,h", "show this help")("field", po::value<std::string>(&field)->default_value(field),
                                                 "rcj (the SSL fields: kickscope sim --help)")(
      "out", po::value<std::string>(&c.out_path), "output log; .gz compresses; truth goes to <name>.truth.jsonl")(
      "seed", po::value<uint64_t>(&c.seed)->default_value(c.seed), "random seed (same seed, same bytes)")(
      "duration", po::value<double>(&c.duration_s)->default_value(c.duration_s, "120"),
      "playing time of both halves in seconds")(
      "robots", po::value<int>(&c.robots_per_team)->default_value(c.robots_per_team), "robots per team, 1 or 2")(
      "noise-mm", po::value<double>(&noise_mm)->default_value(noise_mm, "3"),
      "overhead vision position noise of the log (sigma, mm)")(
      "miss-rate", po::value<double>(&c.vision.miss_rate)->default_value(c.vision.miss_rate, "0.03"),
      "probability that a camera misses an object in a frame")(
      "radio-loss", po::value<double>(&c.radio_byte_loss)->default_value(c.radio_byte_loss, "0"),
      "probability that a radio byte between teammates is lost")(
      "yellow-name", po::value<std::string>(&c.yellow_name)->default_value(c.yellow_name), "yellow team name")(
      "blue-name", po::value<std::string>(&c.blue_name)->default_value(c.blue_name), "blue team name");
  po::variables_map vm;
  if (auto rc = parse_options(name, args, opts, vm)) return *rc;
  if (const auto kind = parse_field_name(field); !kind || *kind != FieldKind::kRoboCupJunior) {
    const std::string why =
        kind ? "the RoboCupJunior simulator runs on rcj only, got '" + field + "'" : kind.error().message;
    std::fprintf(stderr, "kickscope %s: --field: %s\n", name.c_str(), why.c_str());
    return kExitUsage;
  }
  if (!vm["noise-mm"].defaulted()) c.vision.position_sigma_m = 1e-3 * noise_mm;
  if (Status s = sim::validate(c); !s.ok()) {
    std::fprintf(stderr, "kickscope %s: %s\n", name.c_str(), s.error().message.c_str());
    return kExitUsage;
  }
  auto r = sim::run_rcj_match(c);
  if (!r.ok()) {
    std::fprintf(stderr, "kickscope %s: %s\n", name.c_str(), r.error().message.c_str());
    return kExitFailure;
  }
  const sim::TruthCounts& k = r->counts;
  std::printf(
      "Simulated %.0f s of RoboCupJunior play (%d v %d, seed %llu): %s %u - %u %s. %u touches, %u kicks, %u goals, "
      "%u lack-of-progress restarts, %u robots out of bounds. Wrote %s (%llu records, %.1f MB uncompressed, %.0f s "
      "of log) and %s.\n",
      c.duration_s, c.robots_per_team, c.robots_per_team, static_cast<unsigned long long>(c.seed),
      c.yellow_name.c_str(), r->yellow_score, r->blue_score, c.blue_name.c_str(), k.touches, k.kicks, k.goals,
      r->lack_of_progress, r->out_of_bounds, r->log_path.c_str(), static_cast<unsigned long long>(r->records),
      1e-6 * static_cast<double>(r->log_bytes), r->simulated_s, r->truth_path.c_str());
  return kExitOk;
}

int cmd_rcj_sim(const Args& args) {
  return run_rcj_sim("rcj-sim", args);
}

}  // namespace kickscope::cli
