// The sweep page of configs/sweeps/small.yaml opened in a real headless browser: every image must
// load and decode, every link must resolve. Needs Debian's chromium (scripts/install-deps.sh
// installs it) and skips with the reason without it. Label browser. The browser runs as CI runs it,
// as root on a machine with no display: headless, without its sandbox (which refuses root), with a
// fresh profile, and killed after kBrowserSeconds, so that a browser that hangs fails the test.
#include <sys/wait.h>

#include <cstdlib>
#include <regex>

#include <gtest/gtest.h>

#include "es/core/paths.hpp"
#include "sweep_fixture.hpp"

namespace es::sweep {
namespace {

using namespace testing_support;

constexpr int kBrowserSeconds = 180;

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
  const std::filesystem::path checker =
      std::filesystem::path(ES_TEST_SOURCE_DIR) / "tests" / "sweep" / "report_check.html";
  const std::filesystem::path dom = work / "dom.html";
  const std::filesystem::path log = work / "browser.log";
  const std::string url = "file://" + checker.string() + "?page=file://" + std::filesystem::absolute(page).string();
  // /dev/shm is small in containers: --disable-dev-shm-usage keeps the renderer's memory in /tmp.
  const std::string command = "timeout -k 10 " + std::to_string(kBrowserSeconds) + " '" + browser().string() +
                              "' --headless --no-sandbox --disable-gpu --disable-dev-shm-usage --no-first-run "
                              "--no-default-browser-check --user-data-dir='" + (work / "profile").string() +
                              "' --allow-file-access-from-files --virtual-time-budget=60000 --dump-dom '" + url + "' >'" +
                              dom.string() + "' 2>'" + log.string() + "'";
  if (const int status = shell(command); status != 0) {
    const std::string killed = status == 124 ? ", killed after " + std::to_string(kBrowserSeconds) + " s" : "";
    return "browser failed (exit " + std::to_string(status) + killed + "): " + command + "\n" + read_text(log);
  }
  const std::string text = read_text(dom);
  std::smatch match;
  if (!std::regex_search(text, match, std::regex("RESULT ([^<]*)</pre>"))) return "no RESULT in " + dom.string();
  return match[1].str();
}

TEST(SweepReportBrowser, SmallSweepPageLoadsEveryImageAndLink) {
  if (browser().empty()) GTEST_SKIP() << "no headless browser (/usr/bin/chromium or $ES_BROWSER): scripts/install-deps.sh";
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
