// `kickscope mcl [--field ssl-div-a|ssl-div-b|rcj] [--seed S] [--duration T] [--json]`: runs the particle-filter
// localisation experiment in the simulator (evaluation/localization_run.h) and prints its accuracy figures.
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "kickscope/core/units.h"
#include "kickscope/evaluation/localization_run.h"
#include "options.h"

namespace kickscope::cli {
namespace {

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

int cmd_mcl(const Args& args) {
  namespace po = boost::program_options;
  std::string field_name = "rcj";
  uint64_t seed = 1;
  double duration_s = 20.0;
  int particles = 0;
  bool json = false;
  po::options_description opts("kickscope mcl [options]");
  opts.add_options()("help,h", "show this help")("field",
                                                 po::value<std::string>(&field_name)->default_value(field_name),
                                                 "ssl-div-a, ssl-div-b or rcj (older spellings: A or diva, B or divb)")(
      "seed", po::value<uint64_t>(&seed)->default_value(seed), "seed of the simulation and of the filter")(
      "duration", po::value<double>(&duration_s)->default_value(duration_s), "simulated seconds (0 < T <= 600)")(
      "particles", po::value<int>(&particles), "particle count (default 400)")(
      "json", po::bool_switch(&json), "one JSON object instead of the text lines");
  po::variables_map vm;
  if (auto rc = parse_options("mcl", args, opts, vm)) return *rc;
  const auto kind = parse_field_name(field_name);
  if (!kind) {
    std::fprintf(stderr, "kickscope mcl: --field: %s\n", kind.error().message.c_str());
    return kExitUsage;
  }
  const std::string field(to_string(*kind));
  evaluation::LocalizationRunSpec spec = evaluation::localization_spec(*kind);
  if (!(duration_s > 0.0 && duration_s <= 600.0)) {
    std::fprintf(stderr, "kickscope mcl: --duration: expected 0 < T <= 600\n");
    return kExitUsage;
  }
  if (vm.count("particles")) {
    if (particles < 10 || particles > 100000) {
      std::fprintf(stderr, "kickscope mcl: --particles: expected 10 to 100000\n");
      return kExitUsage;
    }
    spec.filter.num_particles = particles;
  }
  spec.seed = seed;
  spec.filter.seed = seed;
  spec.duration_s = duration_s;
  const evaluation::LocalizationRunResult r = evaluation::run_localization(spec);
  if (json) {
    nlohmann::ordered_json j;
    j["field"] = field;
    j["seed"] = seed;
    j["duration_s"] = duration_s;
    j["particles"] = spec.filter.num_particles;
    j["scans"] = r.samples.size();
    j["convergence_time_s"] = number_or_null(r.convergence_time_s);
    j["mad_x_m"] = number_or_null(r.mad_x_m);
    j["mad_y_m"] = number_or_null(r.mad_y_m);
    j["mad_theta_deg"] = number_or_null(r.mad_theta_rad * kDegPerRad);
    j["mad_x_all_m"] = r.mad_x_all_m;
    j["mad_y_all_m"] = r.mad_y_all_m;
    j["final_pos_error_m"] = r.final_pos_error_m;
    j["final_heading_error_deg"] = r.final_heading_error_rad * kDegPerRad;
    j["odometry_final_pos_error_m"] = r.odometry_final_pos_error_m;
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("field %s, seed %llu, %.1f s, %d particles, %zu scans; start %.2f m and %.0f deg off\n", field.c_str(),
                static_cast<unsigned long long>(seed), duration_s, spec.filter.num_particles, r.samples.size(),
                spec.start_offset_m, spec.start_heading_offset_rad * kDegPerRad);
    if (std::isnan(r.convergence_time_s)) {
      std::printf("converged (error < %.0f cm and %.0f deg to the end): never\n", spec.converged_pos_m * 100.0,
                  spec.converged_heading_rad * kDegPerRad);
    } else {
      std::printf("converged (error < %.0f cm and %.0f deg to the end): after %.2f s\n", spec.converged_pos_m * 100.0,
                  spec.converged_heading_rad * kDegPerRad, r.convergence_time_s);
      std::printf("mean absolute deviation after convergence: x %.2f cm, y %.2f cm, heading %.2f deg\n",
                  r.mad_x_m * 100.0, r.mad_y_m * 100.0, r.mad_theta_rad * kDegPerRad);
    }
    std::printf("mean absolute deviation over the whole run: x %.2f cm, y %.2f cm\n", r.mad_x_all_m * 100.0,
                r.mad_y_all_m * 100.0);
    std::printf("final error: %.2f cm, %.2f deg (odometry alone: %.2f cm)\n", r.final_pos_error_m * 100.0,
                r.final_heading_error_rad * kDegPerRad, r.odometry_final_pos_error_m * 100.0);
  }
  return kExitOk;
}

}  // namespace kickscope::cli
