// `kickscope info`: output, --json, exit codes and error texts on stderr.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "kickscope/importers/synthetic_log.h"
#include "support/run.h"
#include "support/temp_dir.h"

namespace kickscope {
namespace {

using testing::read_bytes;
using testing::run_kickscope;
using testing::TempDir;
using testing::write_bytes;

std::string make_log(const TempDir& dir, const std::string& name, bool gzip) {
  ssl_log::SyntheticLogOptions o;
  o.duration_s = 5;
  o.cameras = 2;
  o.robots_per_team = 2;
  o.writer.gzip = gzip;
  const std::string path = dir.file(name);
  EXPECT_TRUE(ssl_log::write_synthetic_log(path, o));
  return path;
}

TEST(info_cli_test, text_and_json) {
  TempDir dir;
  const auto a = make_log(dir, "a.log", false);
  const auto b = make_log(dir, "b.log.gz", true);
  auto r = run_kickscope("info '" + a + "' '" + b + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find(a + "\n  format      SSL_LOG_FILE version 1, plain, not indexed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("SSL_LOG_FILE version 1, gzip"), std::string::npos);
  EXPECT_NE(r.out.find("camera 1: 300 frames, 60.0 Hz"), std::string::npos) << r.out;

  r = run_kickscope("info --json '" + b + "'");
  ASSERT_EQ(r.exit_code, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["compressed"], true);
  EXPECT_EQ(j["teams"]["yellow"], "Synthetic Yellow");
  EXPECT_EQ(j["cameras"].size(), 2u);
}

TEST(info_cli_test, exit_codes_and_errors_on_stderr) {
  TempDir dir;
  const auto good = make_log(dir, "good.log", false);
  auto bytes = read_bytes(good);
  bytes.resize(bytes.size() - 3);
  const std::string cut = dir.file("cut.log");
  write_bytes(cut, bytes);
  auto r = run_kickscope("info '" + cut + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(cut + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("truncated record: payload has"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("end         truncated"), std::string::npos);

  r = run_kickscope("info '" + dir.file("missing.log") + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err, dir.file("missing.log") + ": cannot open: No such file or directory\n");

  r = run_kickscope("info");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "kickscope info: no input files (see --help)\n");

  r = run_kickscope("info --bogus");
  EXPECT_EQ(r.exit_code, 2);

  r = run_kickscope("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("kickscope: unknown command 'frobnicate'", 0), 0u);
}

}  // namespace
}  // namespace kickscope
