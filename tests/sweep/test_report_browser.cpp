// The sweep page of configs/sweeps/small.yaml opened in a real headless browser: every image must
// load and decode, every link must resolve. Needs Debian's chromium (scripts/install-deps.sh
// --browser) and skips with the reason without it. Label browser.
#include <sys/wait.h>

#include <cstdlib>
#include <regex>

#include <gtest/gtest.h>

#include "es/core/paths.hpp"
#include "sweep_fixture.hpp"

namespace es::sweep {
namespace {

using namespace testing_support;

std::filesystem::path browser() {
  // $ES_BROWSER names another chromium-like browser (or, naming nothing, none: the skip).
  if (const char* path = std::getenv("ES_BROWSER")) return std::filesystem::exists(path) ? path : "";
  for (const char* path : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"}) {
    if (std::filesystem::exists(path)) return path;
  }
  return {};
}

std::filesystem::path bin(const std::string& tool) {
  const char* dir = std::getenv("ES_BIN_DIR");
  return std::filesystem::path(dir ? dir : "bin") / tool;
}

int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// What the checker page wrote after loading `page`: "images=N links=M broken=K\n<the broken ones>".
std::string check_in_browser(const std::filesystem::path& page, const std::filesystem::path& work) {
  const std::filesystem::path checker = source_dir() / "tests" / "sweep" / "report_check.html";
  const std::filesystem::path dom = work / "dom.html";
  const std::string url = "file://" + checker.string() + "?page=file://" + std::filesystem::absolute(page).string();
  const std::string command = "'" + browser().string() +
                              "' --headless --no-sandbox --disable-gpu --allow-file-access-from-files "
                              "--virtual-time-budget=60000 --dump-dom '" + url + "' >'" + dom.string() + "' 2>/dev/null";
  if (shell(command) != 0) return "browser failed: " + command;
  const std::string text = read_text(dom);
  std::smatch match;
  if (!std::regex_search(text, match, std::regex("RESULT ([^<]*)</pre>"))) return "no RESULT in " + dom.string();
  return match[1].str();
}

TEST(SweepReportBrowser, SmallSweepPageLoadsEveryImageAndLink) {
  if (browser().empty()) GTEST_SKIP() << "no headless browser (/usr/bin/chromium or $ES_BROWSER): scripts/install-deps.sh --browser";
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "no /usr/bin/python3 with matplotlib: the page's figures cannot be drawn";
  }
  ASSERT_TRUE(std::filesystem::exists(bin("es-sweep"))) << bin("es-sweep");
  // In the user cache, so that a second run reuses the finished runs of the same code.
  const std::filesystem::path sweep = user_cache_dir() / "test_report_browser" / "small";
  const std::filesystem::path work = fresh_dir("report_browser");
  ASSERT_EQ(shell("'" + bin("es-sweep").string() + "' '" + (configs_dir() / "sweeps" / "small.yaml").string() +
                  "' --out '" + sweep.string() + "' -j 2 >'" + (work / "sweep.log").string() + "' 2>&1"),
            0)
      << read_text(work / "sweep.log");

  const std::string result = check_in_browser(sweep / "report.html", work);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(result, m, std::regex("images=(\\d+) links=(\\d+) broken=(\\d+)"))) << result;
  // 12 run thumbnails and 2 heatmaps; each thumbnail links to its figure.
  EXPECT_GE(std::stoi(m[1]), 14) << result;
  EXPECT_GE(std::stoi(m[2]), 12) << result;
  EXPECT_EQ(std::stoi(m[3]), 0) << result;

  // The checker itself finds what is broken.
  write_text(work / "broken" / "report.html", "<img src=\"none.png\"><a href=\"nothing.csv\">x</a>");
  EXPECT_NE(check_in_browser(work / "broken" / "report.html", work).find("broken=2"), std::string::npos);
}

}  // namespace
}  // namespace es::sweep
