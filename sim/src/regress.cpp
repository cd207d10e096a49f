// Stored-run manifests for `kickscope regress`: strict JSON parsing, baseline comparison, table, JUnit XML and
// the explicit baseline rewrite.
#include "kickscope/sim/regress.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "kickscope/core/json_reader.h"
#include "kickscope/core/text.h"
#include "kickscope/core/units.h"

namespace kickscope::sim {
namespace {

using json::ContentError;
using json::Json;
using json::ObjectReader;

void require_positive(double v, const std::string& where) {
  if (!(v > 0.0)) throw ContentError{where, "must be > 0"};
}

control::AntiWindup parse_anti_windup(const std::string& s, const std::string& where) {
  if (s == "none") return control::AntiWindup::kNone;
  if (s == "clamping") return control::AntiWindup::kClamping;
  if (s == "conditional") return control::AntiWindup::kConditional;
  if (s == "back_calculation") return control::AntiWindup::kBackCalculation;
  throw ContentError{where, "expected none, clamping, conditional or back_calculation"};
}

void parse_pid(const Json& j, const std::string& where, control::PidConfig& pid) {
  ObjectReader r(j, where);
  r.number("kp", pid.gains.kp);
  r.number("ki", pid.gains.ki);
  r.number("kd", pid.gains.kd);
  r.number("output_min", pid.output_min);
  r.number("output_max", pid.output_max);
  std::string aw;
  r.string("anti_windup", aw);
  if (!aw.empty()) pid.anti_windup = parse_anti_windup(aw, r.key_path("anti_windup"));
  r.number("tracking_time_s", pid.tracking_time_s);
  r.number("derivative_filter_tau_s", pid.derivative_filter_tau_s);
  r.number("setpoint_weight", pid.setpoint_weight);
  r.finish();
  if (!(pid.output_min < pid.output_max)) throw ContentError{where, "output_min must be below output_max"};
}

void parse_limits(const Json& j, const std::string& where, control::ProfileLimits& limits) {
  ObjectReader r(j, where);
  r.number("max_acc_mps2", limits.max_acc_mps2);
  r.number("max_vel_mps", limits.max_vel_mps);
  r.finish();
  require_positive(limits.max_acc_mps2, where + ".max_acc_mps2");
  require_positive(limits.max_vel_mps, where + ".max_vel_mps");
}

firmware::ControllerConfig parse_controller(const Json& j) {
  ObjectReader r(j, "controller");
  std::string preset = "trapezoid_test";
  r.string("preset", preset);
  firmware::ControllerConfig c;
  if (preset == "trapezoid_test") {
    c = firmware::ControllerConfig::trapezoid_test();
  } else if (preset == "match") {
    c = firmware::ControllerConfig::match();
  } else {
    throw ContentError{"controller.preset", "expected trapezoid_test or match"};
  }
  if (const Json* v = r.find("translation")) parse_limits(*v, "controller.translation", c.translation);
  r.number("max_alpha_radps2", c.max_alpha_radps2);
  r.number("max_omega_radps", c.max_omega_radps);
  r.number("max_wheel_speed_radps", c.max_wheel_speed_radps);
  if (const Json* v = r.find("pid_xy")) parse_pid(*v, "controller.pid_xy", c.pid_xy);
  if (const Json* v = r.find("pid_omega")) parse_pid(*v, "controller.pid_omega", c.pid_omega);
  r.number("feedforward_gain", c.feedforward_gain);
  r.number("estimator_tau_s", c.estimator_tau_s);
  r.boolean("omega_from_gyro", c.omega_from_gyro);
  std::string estimator;
  r.string("estimator", estimator);
  if (estimator == "kalman") {
    c.estimator = firmware::EstimatorKind::kKalman;
  } else if (estimator == "encoder" || estimator.empty()) {
    c.estimator = firmware::EstimatorKind::kEncoder;
  } else {
    throw ContentError{"controller.estimator", "expected encoder or kalman"};
  }
  r.number("link_timeout_s", c.link_timeout_s);
  r.finish();
  require_positive(static_cast<double>(c.max_omega_radps), "controller.max_omega_radps");
  require_positive(static_cast<double>(c.max_wheel_speed_radps), "controller.max_wheel_speed_radps");
  return c;
}

void parse_robot(const Json& j, RobotParams& p) {
  ObjectReader r(j, "scenario.robot");
  r.number("radius_m", p.radius_m);
  r.number("mass_kg", p.mass_kg);
  r.number("inertia_kgm2", p.inertia_kgm2);
  r.number("wheel_inertia_kgm2", p.wheel_inertia_kgm2);
  r.number("motor_gain_nm_per_radps", p.motor_gain_nm_per_radps);
  r.number("motor_max_torque_nm", p.motor_max_torque_nm);
  r.number("friction_static", p.friction_static);
  r.number("friction_kinetic", p.friction_kinetic);
  r.number("gyro_noise_radps", p.gyro_noise_radps);
  r.number("accel_noise_mps2", p.accel_noise_mps2);
  r.finish();
  require_positive(p.mass_kg, "scenario.robot.mass_kg");
  require_positive(p.inertia_kgm2, "scenario.robot.inertia_kgm2");
}

ScenarioKind parse_kind(const std::string& kind) {
  if (kind == "commands") return ScenarioKind::kCommands;
  if (kind == "heading_step") return ScenarioKind::kHeadingStep;
  if (kind == "goto") return ScenarioKind::kGoTo;
  if (kind == "intercept") return ScenarioKind::kIntercept;
  if (kind == "pass") return ScenarioKind::kPass;
  if (kind == "ball_follow") return ScenarioKind::kBallFollow;
  throw ContentError{"scenario.kind", "expected commands, heading_step, goto, intercept, pass or ball_follow"};
}

/// scenario.commands: knots [t, vx, vy, omega] with increasing times.
std::vector<CommandKnot> parse_commands(const Json& v) {
  if (!v.is_array()) throw ContentError{"scenario.commands", "expected an array of [t, vx, vy, omega]"};
  std::vector<CommandKnot> commands;
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string where = "scenario.commands[" + std::to_string(i) + "]";
    const Json& k = v[i];
    if (!k.is_array() || k.size() != 4) throw ContentError{where, "expected [t, vx, vy, omega]"};
    CommandKnot knot{ObjectReader::as_number(k[0], where), ObjectReader::as_number(k[1], where),
                     ObjectReader::as_number(k[2], where), ObjectReader::as_number(k[3], where)};
    if (!commands.empty() && !(knot.t_s > commands.back().t_s)) throw ContentError{where, "times must increase"};
    commands.push_back(knot);
  }
  return commands;
}

/// scenario.heading_steps: [t, heading] with increasing times.
std::vector<HeadingStep> parse_heading_steps(const Json& v) {
  if (!v.is_array()) throw ContentError{"scenario.heading_steps", "expected an array of [t, heading]"};
  std::vector<HeadingStep> steps;
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string where = "scenario.heading_steps[" + std::to_string(i) + "]";
    const Vec2 th = ObjectReader::as_vec2(v[i], where);
    if (!steps.empty() && !(th.x() > steps.back().t_s)) throw ContentError{where, "times must increase"};
    steps.push_back({th.x(), th.y()});
  }
  return steps;
}

/// An array of [x, y] at `where` (scenario.obstacles_m, scenario.pass_targets_m).
std::vector<Vec2> parse_points(const Json& v, const std::string& where) {
  if (!v.is_array()) throw ContentError{where, "expected an array of [x, y]"};
  std::vector<Vec2> points;
  for (size_t i = 0; i < v.size(); ++i)
    points.push_back(ObjectReader::as_vec2(v[i], where + "[" + std::to_string(i) + "]"));
  return points;
}

void parse_ball_follow(const Json& v, BallFollowSpec& spec) {
  ObjectReader bf(v, "scenario.ball_follow");
  bf.number("horizon_s", spec.horizon_s);
  bf.number("ball_turn_radps", spec.ball_turn_radps);
  bf.number("a21", spec.a21);
  bf.finish();
  require_positive(spec.horizon_s, "scenario.ball_follow.horizon_s");
  if (spec.horizon_s > 10.0) throw ContentError{"scenario.ball_follow.horizon_s", "must be at most 10 s"};
  if (spec.a21 < 0.0) throw ContentError{"scenario.ball_follow.a21", "must be >= 0"};
}

/// scenario.recorded: the real-log source of a commands scenario `s` (which has no knots of its own).
RecordedSource parse_recorded(const Json& v, const ScenarioSpec& s) {
  ObjectReader rec(v, "scenario.recorded");
  RecordedSource src;
  rec.string("commands_csv", src.commands_csv);
  rec.string("poses_csv", src.poses_csv);
  rec.integer("robot_id", src.robot_id, 0, 255);
  rec.string("team", src.team);
  rec.number("t_start_s", src.t_start_s);
  rec.number("t_end_s", src.t_end_s);
  rec.finish();
  if (src.commands_csv.empty() || src.poses_csv.empty()) {
    throw ContentError{"scenario.recorded", "needs commands_csv and poses_csv"};
  }
  if (s.kind != ScenarioKind::kCommands) throw ContentError{"scenario.recorded", "needs kind commands"};
  if (!s.commands.empty()) throw ContentError{"scenario.recorded", "give either commands or recorded"};
  if (src.t_end_s - src.t_start_s > 60.0) throw ContentError{"scenario.recorded", "window longer than 60 s"};
  return src;
}

/// The checks of a whole scenario once every key is read.
void check_scenario(const ScenarioSpec& s, bool recorded) {
  require_positive(s.duration_s, "scenario.duration_s");
  if (s.duration_s > 60.0) throw ContentError{"scenario.duration_s", "must be at most 60 s"};
  require_positive(s.physics_dt_s, "scenario.physics_dt_s");
  if (s.physics_dt_s > 0.01) throw ContentError{"scenario.physics_dt_s", "must be at most 0.01 s"};
  require_positive(s.ai_rate_hz, "scenario.ai_rate_hz");
  if (s.command_latency_s < 0.0) throw ContentError{"scenario.command_latency_s", "must be >= 0"};
  if (s.kind == ScenarioKind::kCommands && s.commands.empty() && !recorded) {
    throw ContentError{"scenario.commands", "a commands scenario needs at least one knot"};
  }
  if (s.kind == ScenarioKind::kPass && s.pass_targets_m.empty()) {
    throw ContentError{"scenario.pass_targets_m", "a pass scenario needs at least one teammate"};
  }
  if (s.kind == ScenarioKind::kHeadingStep && s.heading_steps.empty()) {
    throw ContentError{"scenario.heading_steps", "a heading_step scenario needs at least one step"};
  }
}

/// `recorded` receives the real-log source when the scenario has one (loaded by parse_manifest afterwards).
ScenarioSpec parse_scenario(const Json& j, std::optional<RecordedSource>& recorded) {
  ObjectReader r(j, "scenario");
  ScenarioSpec s;
  std::string kind;
  r.string("kind", kind);
  s.kind = parse_kind(kind);
  if (const Json* v = r.find("seed")) {
    if (!v->is_number_unsigned()) throw ContentError{"scenario.seed", "expected a non-negative integer"};
    s.seed = v->get<uint64_t>();
  }
  if (const Json* v = r.find("robot")) parse_robot(*v, s.robot);
  r.number("duration_s", s.duration_s);
  r.number("physics_dt_s", s.physics_dt_s);
  r.integer("physics_steps_per_control", s.physics_steps_per_control, 1, 100);
  r.number("ai_rate_hz", s.ai_rate_hz);
  r.number("command_latency_s", s.command_latency_s);
  if (const Json* v = r.find("start_pose")) {
    if (!v->is_array() || v->size() != 3) throw ContentError{"scenario.start_pose", "expected [x, y, theta]"};
    s.start_pos_m = Vec2(ObjectReader::as_number((*v)[0], "scenario.start_pose[0]"),
                         ObjectReader::as_number((*v)[1], "scenario.start_pose[1]"));
    s.start_theta_rad = ObjectReader::as_number((*v)[2], "scenario.start_pose[2]");
  }
  if (const Json* v = r.find("commands")) s.commands = parse_commands(*v);
  r.boolean("hold", s.hold);
  r.vec2("field_vel_mps", s.field_vel_mps);
  if (const Json* v = r.find("heading_steps")) s.heading_steps = parse_heading_steps(*v);
  r.number("heading_gain_per_s", s.heading_gain_per_s);
  r.number("heading_tol_rad", s.heading_tol_rad);
  if (const Json* v = r.find("ai_limits")) parse_limits(*v, "scenario.ai_limits", s.ai_limits);
  r.vec2("target_m", s.target_m);
  if (const Json* v = r.find("obstacles_m")) s.obstacles_m = parse_points(*v, "scenario.obstacles_m");
  r.number("clearance_m", s.clearance_m);
  r.number("target_tol_m", s.target_tol_m);
  r.vec2("ball_pos_m", s.ball_pos_m);
  r.vec2("ball_vel_mps", s.ball_vel_mps);
  r.number("reach_m", s.reach_m);
  if (const Json* v = r.find("pass_targets_m")) s.pass_targets_m = parse_points(*v, "scenario.pass_targets_m");
  r.number("pass_tol_m", s.pass_tol_m);
  r.number("aim_tol_rad", s.aim_tol_rad);
  if (const Json* v = r.find("ball_follow")) parse_ball_follow(*v, s.ball_follow);
  if (const Json* v = r.find("recorded")) recorded = parse_recorded(*v, s);
  r.finish();
  check_scenario(s, recorded.has_value());
  return s;
}

MetricSpec parse_metric(const Json& j, size_t index) {
  const std::string where = "metrics[" + std::to_string(index) + "]";
  ObjectReader r(j, where);
  MetricSpec m;
  r.string("name", m.name);
  if (m.name.empty()) throw ContentError{where + ".name", "missing"};
  const Json* b = r.find("baseline");
  if (b == nullptr) throw ContentError{where + ".baseline", "missing (null for not reached)"};
  m.baseline = b->is_null() ? kNaN : ObjectReader::as_number(*b, where + ".baseline");
  const bool has_abs = r.find("abs_tol") != nullptr, has_rel = r.find("rel_tol") != nullptr;
  if (!has_abs && !has_rel) throw ContentError{where, "needs abs_tol and/or rel_tol"};
  r.number("abs_tol", m.abs_tol);
  r.number("rel_tol", m.rel_tol);
  if (m.abs_tol < 0.0 || m.rel_tol < 0.0) throw ContentError{where, "tolerances must be >= 0"};
  std::string better = "lower";
  r.string("better", better);
  if (better == "lower") {
    m.better = Better::kLower;
  } else if (better == "higher") {
    m.better = Better::kHigher;
  } else {
    throw ContentError{where + ".better", "expected lower or higher"};
  }
  r.finish();
  return m;
}

Result<std::string> read_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Error{path + ": no such run file"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot read file"};
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string fmt(double v) {
  return std::isnan(v) ? "n/a" : format_text("%.4g", v);
}

std::string xml_escape(std::string_view s) {
  return escape_markup(s);
}

bool all_scalars(const Json& j) {
  for (const Json& e : j) {
    if (e.is_structured()) return false;
  }
  return true;
}

/// Pretty JSON that keeps number arrays ([x, y], command knots) on one line, so a run file stays readable.
void dump_readable(const Json& j, int indent, std::string& out) {
  const std::string pad(static_cast<size_t>(indent + 2), ' ');
  if (j.is_object() && !j.empty()) {
    out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out += ",\n";
      first = false;
      out += pad + Json(it.key()).dump() + ": ";
      dump_readable(it.value(), indent + 2, out);
    }
    out += "\n" + std::string(static_cast<size_t>(indent), ' ') + "}";
  } else if (j.is_array() && !j.empty() && !all_scalars(j)) {
    out += "[\n";
    bool first = true;
    for (const Json& e : j) {
      if (!first) out += ",\n";
      first = false;
      out += pad;
      dump_readable(e, indent + 2, out);
    }
    out += "\n" + std::string(static_cast<size_t>(indent), ' ') + "]";
  } else if (j.is_array()) {
    out += "[";
    bool first = true;
    for (const Json& e : j) {
      if (!first) out += ", ";
      first = false;
      out += e.dump();
    }
    out += "]";
  } else {
    out += j.dump();
  }
}

}  // namespace

Result<Manifest> parse_manifest(std::string_view text, const std::string& path) {
  return json::read_document(text, path, "run file", [&](const Json& document) -> Result<Manifest> {
    ObjectReader r(document, "");
    std::string format;
    r.string("format", format);
    if (format != "kickscope-run/1") throw ContentError{"format", "expected \"kickscope-run/1\""};
    Manifest m;
    m.path = path;
    r.string("name", m.name);
    if (m.name.empty()) throw ContentError{"name", "missing"};
    r.string("description", m.description);
    const Json* scenario = r.find("scenario");
    if (scenario == nullptr) throw ContentError{"scenario", "missing"};
    std::optional<RecordedSource> recorded;
    m.scenario = parse_scenario(*scenario, recorded);
    if (recorded) {
      // Recorded-data paths are relative to the run file's folder.
      const std::filesystem::path dir = std::filesystem::path(path).parent_path();
      recorded->commands_csv = (dir / recorded->commands_csv).lexically_normal().string();
      recorded->poses_csv = (dir / recorded->poses_csv).lexically_normal().string();
      const Status st = load_recorded(*recorded, m.scenario);
      if (!st) return Error{path + ": scenario.recorded: " + st.error().message};
    }
    const Json* controller = r.find("controller");
    if (controller == nullptr) throw ContentError{"controller", "missing"};
    m.controller = parse_controller(*controller);
    const Json* metrics = r.find("metrics");
    if (metrics == nullptr || !metrics->is_array() || metrics->empty()) {
      throw ContentError{"metrics", "expected a non-empty array"};
    }
    std::set<std::string> names;
    for (size_t i = 0; i < metrics->size(); ++i) {
      m.metrics.push_back(parse_metric((*metrics)[i], i));
      if (!names.insert(m.metrics.back().name).second) {
        throw ContentError{"metrics[" + std::to_string(i) + "].name", "duplicate metric " + m.metrics.back().name};
      }
    }
    r.finish();
    return m;
  });
}

Result<Manifest> load_manifest(const std::string& path) {
  auto text = read_file(path);
  if (!text) return text.error();
  return parse_manifest(*text, path);
}

std::string_view to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::kOk:
      return "ok";
    case Verdict::kBetter:
      return "better";
    case Verdict::kWorse:
      return "WORSE";
  }
  return "?";
}

bool RunResult::regressed() const {
  for (const MetricResult& m : metrics) {
    if (m.verdict == Verdict::kWorse) return true;
  }
  return false;
}

Result<std::vector<MetricResult>> compare_metrics(const Manifest& manifest, const std::map<std::string, double>& now) {
  std::vector<MetricResult> out;
  for (const MetricSpec& spec : manifest.metrics) {
    const auto it = now.find(spec.name);
    if (it == now.end()) return Error{manifest.path + ": metrics." + spec.name + ": not produced by this scenario"};
    MetricResult r;
    r.name = spec.name;
    r.baseline = spec.baseline;
    r.now = it->second;
    r.delta = r.now - r.baseline;
    r.allowed = std::max(spec.abs_tol, spec.rel_tol * std::abs(spec.baseline));
    const bool base_nan = std::isnan(r.baseline), now_nan = std::isnan(r.now);
    if (base_nan && now_nan) {
      r.verdict = Verdict::kOk;
    } else if (now_nan) {
      r.verdict = Verdict::kWorse;  // reached before, not any more
    } else if (base_nan) {
      r.verdict = Verdict::kBetter;
    } else {
      const double worsening = spec.better == Better::kLower ? r.delta : -r.delta;
      r.verdict = worsening > r.allowed ? Verdict::kWorse : (-worsening > r.allowed ? Verdict::kBetter : Verdict::kOk);
    }
    out.push_back(r);
  }
  return out;
}

Status write_baselines(const std::string& path, const std::map<std::string, double>& now) {
  auto text = read_file(path);
  if (!text) return text.error();
  auto document = json::parse(*text, path, "run file");
  if (!document) return document.error();
  if (!document->is_object() || !document->contains("metrics") || !(*document)["metrics"].is_array()) {
    return Error{path + ": metrics: expected a non-empty array"};
  }
  for (Json& m : (*document)["metrics"]) {
    if (!m.is_object() || !m.contains("name") || !m["name"].is_string()) {
      return Error{path + ": metrics: every metric needs a name"};
    }
    const auto it = now.find(m["name"].get<std::string>());
    if (it == now.end()) return Error{path + ": metrics." + m["name"].get<std::string>() + ": not produced"};
    if (std::isnan(it->second)) {
      m["baseline"] = nullptr;
    } else {
      // Six significant digits: stable in the file, far below any sensible tolerance.
      m["baseline"] = std::stod(format_text("%.6g", it->second));
    }
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return Error{tmp + ": cannot write file"};
    std::string pretty;
    dump_readable(*document, 0, pretty);
    out << pretty << "\n";
    if (!out.flush()) return Error{tmp + ": write failed"};
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return Error{path + ": cannot replace file (" + ec.message() + ")"};
  return Ok{};
}

std::string format_table(const std::vector<RunResult>& runs) {
  std::string out = format_text("%-22s %-32s %10s %10s %10s %10s  %s\n", "run", "metric", "baseline", "now", "delta",
                                "allowed", "verdict");
  for (const RunResult& run : runs) {
    if (!run.error.empty()) {
      out += run.error + "\n";
      continue;
    }
    for (const MetricResult& m : run.metrics) {
      out += format_text("%-22s %-32s %10s %10s %10s %10s  %s\n", run.name.c_str(), m.name.c_str(),
                         fmt(m.baseline).c_str(), fmt(m.now).c_str(), fmt(m.delta).c_str(), fmt(m.allowed).c_str(),
                         std::string(to_string(m.verdict)).c_str());
    }
    if (run.updated) out += run.name + ": baseline rewritten in " + run.path + "\n";
  }
  return out;
}

std::string junit_xml(const std::vector<RunResult>& runs) {
  int tests = 0, failures = 0, errors = 0;
  std::string suites;
  for (const RunResult& run : runs) {
    const std::string name = xml_escape(run.name.empty() ? run.path : run.name);
    if (!run.error.empty()) {
      ++tests;
      ++errors;
      suites += "  <testsuite name=\"" + name + "\" tests=\"1\" failures=\"0\" errors=\"1\">\n";
      suites += "    <testcase classname=\"regress." + name + "\" name=\"load\">\n      <error message=\"" +
                xml_escape(run.error) + "\"/>\n    </testcase>\n  </testsuite>\n";
      continue;
    }
    int suite_failures = 0;
    std::string cases;
    for (const MetricResult& m : run.metrics) {
      ++tests;
      cases += "    <testcase classname=\"regress." + name + "\" name=\"" + xml_escape(m.name) + "\"";
      if (m.verdict == Verdict::kWorse) {
        ++suite_failures;
        cases += ">\n      <failure message=\"" + xml_escape(m.name) + " got worse: baseline " + fmt(m.baseline) +
                 ", now " + fmt(m.now) + ", allowed change " + fmt(m.allowed) + "\"/>\n    </testcase>\n";
      } else {
        cases += "/>\n";
      }
    }
    failures += suite_failures;
    suites += "  <testsuite name=\"" + name + "\" tests=\"" + std::to_string(run.metrics.size()) + "\" failures=\"" +
              std::to_string(suite_failures) + "\" errors=\"0\">\n" + cases + "  </testsuite>\n";
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"kickscope regress\" tests=\"" +
         std::to_string(tests) + "\" failures=\"" + std::to_string(failures) + "\" errors=\"" + std::to_string(errors) +
         "\">\n" + suites + "</testsuites>\n";
}

}  // namespace kickscope::sim
