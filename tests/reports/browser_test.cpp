// index.html in headless Chromium: every referenced image exists and loads (skipped where chromium is absent).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>

#include "fixture.h"
#include "kickscope/reports/report.h"

namespace kickscope::reports {
namespace {

namespace fs = std::filesystem;

std::string find_chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (fs::exists(p)) return p;
  }
  return {};
}

std::string run_command(const std::string& cmd) {
  struct Closer {
    void operator()(std::FILE* f) const { pclose(f); }
  };
  std::unique_ptr<std::FILE, Closer> pipe(popen(cmd.c_str(), "r"));
  if (!pipe) return {};
  std::string out;
  std::array<char, 4096> buf;
  for (size_t n; (n = std::fread(buf.data(), 1, buf.size(), pipe.get())) > 0;) out.append(buf.data(), n);
  return out;
}

TEST(browser_test, every_image_of_index_html_loads) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium is not installed (apt-get install chromium): browser check skipped";
  const fs::path dir = fs::path(KICKSCOPE_BINARY_DIR) / "tests" / "reports_browser";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = (dir / "matches.db").string();
  fixture::write_sample_db(db);
  auto files = write_report({db, std::nullopt, (dir / "out").string()});
  ASSERT_TRUE(files.ok()) << files.error().message;

  std::ifstream in(files->index_html);
  std::stringstream html;
  html << in.rdbuf();
  const std::string page = html.str();
  const std::regex img_re("<img src=\"([^\"]+)\"");
  size_t referenced = 0;
  for (auto it = std::sregex_iterator(page.begin(), page.end(), img_re); it != std::sregex_iterator(); ++it) {
    ++referenced;
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / (*it)[1].str())) << (*it)[1].str();
  }
  ASSERT_EQ(referenced, files->images.size());

  auto dump = [&](const fs::path& index) {
    const fs::path profile = dir / "profile";
    fs::remove_all(profile);
    return run_command(chromium +
                       " --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking "
                       "--disable-component-update --disable-sync --allow-file-access-from-files "
                       "--virtual-time-budget=10000 --user-data-dir=" +
                       profile.string() + " --dump-dom 'file://" + fs::absolute(index).string() + "' 2>/dev/null");
  };
  const std::string dom = dump(files->index_html);
  ASSERT_NE(dom.find("data-images-loaded"), std::string::npos) << "the page's load script did not run:\n"
                                                               << dom.substr(0, 500);
  EXPECT_NE(dom.find("data-images-loaded=\"" + std::to_string(referenced) + "\""), std::string::npos);
  EXPECT_NE(dom.find("data-images-failed=\"0\""), std::string::npos);

  // Remove one image: the same page now reports it.
  fs::remove(files->images.front());
  const std::string broken = dump(files->index_html);
  EXPECT_NE(broken.find("data-images-failed=\"1\""), std::string::npos);
  EXPECT_NE(broken.find("image missing: " + fs::path(files->images.front()).filename().string()), std::string::npos);
}

}  // namespace
}  // namespace kickscope::reports
