// A full disk during an import, a report and a simulated match: the import fails with a clear message (exit 4),
// the matches stored before stay stored and readable; the report and the simulator fail the same way and leave
// no file behind. The disk is a small
// tmpfs, so the test needs root and the mount system call (it skips with a message where it has neither).
#include <sys/mount.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/run.h"
#include "support/temp_dir.h"

namespace kickscope::pipeline {
namespace {

namespace fs = std::filesystem;

/// A tmpfs of `size` mounted at a folder of its own for the test's lifetime.
class SmallDisk {
 public:
  SmallDisk(const fs::path& at, const std::string& size) : at_(at) {
    fs::create_directories(at_);
    mounted_ = ::mount("tmpfs", at_.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount(at_.c_str());
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;
  bool mounted() const { return mounted_; }
  std::string file(const std::string& name) const { return (at_ / name).string(); }

 private:
  fs::path at_;
  bool mounted_ = false;
};

/// Fills what is left of the disk.
void fill(const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  const std::vector<char> block(1 << 16, 'x');
  while (out.write(block.data(), static_cast<std::streamsize>(block.size()))) {
  }
}

TEST(disk_full, an_import_and_a_report_fail_cleanly_and_keep_what_was_stored) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs";
  kickscope::testing::TempDir dir;
  SmallDisk disk(dir.path() / "disk", "3m");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here";
  const std::string small = dir.file("small.log"), large = dir.file("large.log"), db = disk.file("m.db");
  for (const auto& [log, args] : {std::pair{small, "--division B --players 1 --duration 2 --seed 4"},
                                  std::pair{large, "--division B --players 6 --duration 60 --seed 3"}}) {
    const auto r = kickscope::testing::run_kickscope(std::string("sim ") + args + " --out '" + log + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto first = kickscope::testing::run_kickscope("import '" + small + "' --db '" + db + "'");
  ASSERT_EQ(first.exit_code, 0) << first.err;

  const auto full = kickscope::testing::run_kickscope("import '" + large + "' --db '" + db + "'");
  EXPECT_EQ(full.exit_code, 4) << full.err;
  EXPECT_NE(full.err.find(db + ": cannot store the match (commit): database or disk is full"), std::string::npos)
      << full.err;
  // The first match is still there, and the file passes the readers' check.
  const auto after = kickscope::testing::run_kickscope("analyze --db '" + db + "'");
  EXPECT_EQ(after.exit_code, 0) << after.err;
  EXPECT_NE(after.out.find("small.log"), std::string::npos) << after.out;
  EXPECT_EQ(after.out.find("large.log"), std::string::npos) << after.out;

  fill(disk.file("filler"));
  const std::string out = disk.file("report");
  const auto report = kickscope::testing::run_kickscope("report --db '" + db + "' --out '" + out + "'");
  EXPECT_EQ(report.exit_code, 4) << report.err;
  EXPECT_NE(report.err.find("cannot write"), std::string::npos) << report.err;
  ASSERT_TRUE(fs::is_directory(out));
  EXPECT_TRUE(fs::is_empty(out)) << "a failed report left files behind";
}

TEST(disk_full, a_full_temporary_folder_fails_the_import_with_its_reason_and_stores_nothing) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs";
  kickscope::testing::TempDir dir;
  SmallDisk tmp(dir.path() / "tmp", "1m");
  if (!tmp.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here";
  std::vector<std::string> logs;
  for (int i = 0; i < 2; ++i) {
    logs.push_back(dir.file("m" + std::to_string(i) + ".log"));
    const auto r = kickscope::testing::run_kickscope("sim --division B --players 3 --duration 20 --seed " +
                                                     std::to_string(30 + i) + " --out '" + logs.back() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  fill(tmp.file("filler"));
  const std::string env = "env TMPDIR='" + tmp.file("") + "' ";
  // In parallel the finished analyses keep their samples in temporary files; in sequence the velocity tracking
  // keeps the telemetry there.
  for (const char* jobs : {" -j 2", ""}) {
    SCOPED_TRACE(*jobs ? "parallel" : "sequential");
    const std::string db = dir.file(*jobs ? "par.db" : "seq.db");
    const auto r = kickscope::testing::run_kickscope(
        "import" + std::string(jobs) + " '" + logs[0] + "' '" + logs[1] + "' --db '" + db + "'", env);
    EXPECT_EQ(r.exit_code, 4) << r.err;
    // The kickscope spool's reason, or SQLite's own (its statement journals live in TMPDIR too).
    const bool named =
        r.err.find("temporary file") != std::string::npos && r.err.find("No space left on device") != std::string::npos;
    EXPECT_TRUE(named || r.err.find("database or disk is full") != std::string::npos) << r.err;
    EXPECT_NE(r.err.find(logs[0] + ": "), std::string::npos) << r.err;
    const auto rows = kickscope::testing::run_kickscope("analyze --db '" + db + "'");
    EXPECT_EQ(rows.out.find(".log"), std::string::npos) << "a match was stored: " << rows.out;
  }
}

TEST(disk_full, a_simulated_match_fails_with_the_reason_and_leaves_no_file) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs";
  kickscope::testing::TempDir dir;
  SmallDisk disk(dir.path() / "disk", "2m");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here";
  // The log is written (and compressed) on threads of their own: their failure still ends the command.
  for (const char* name : {"m.log", "m.log.gz"}) {
    SCOPED_TRACE(name);
    const std::string log = disk.file(name);
    const auto r =
        kickscope::testing::run_kickscope("sim --division B --players 6 --duration 60 --seed 3 --out '" + log + "'");
    EXPECT_EQ(r.exit_code, 4) << r.err;
    EXPECT_NE(r.err.find(log + ": write failed: No space left on device"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(disk.file(""))) << "a failed simulation left files behind";
  }
}

}  // namespace
}  // namespace kickscope::pipeline
