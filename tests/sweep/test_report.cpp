// report.html from a fake sweep: its sections, the failures with their reasons, the provenance,
// and every relative link and image pointing at a file of the sweep directory.
#include <regex>
#include <set>

#include <gtest/gtest.h>

#include "es/sweep/executor.hpp"
#include "es/sweep/fake_run.hpp"
#include "es/sweep/report.hpp"
#include "es/sweep/sha256.hpp"
#include "es/sweep/results.hpp"
#include "sweep_fixture.hpp"

namespace es::sweep {
namespace {

using namespace testing_support;

/// The src and href values of `html`, entities undone for the only one we write (&amp;).
std::vector<std::string> references(const std::string& html) {
  std::vector<std::string> out;
  const std::regex attribute("(?:src|href)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), attribute); it != std::sregex_iterator(); ++it) {
    out.push_back(std::regex_replace((*it)[1].str(), std::regex("&amp;"), "&"));
  }
  return out;
}

TEST(SweepReport, SectionsFailuresProvenanceAndLinksThatResolve) {
  const std::filesystem::path dir = fresh_dir("report");
  // A contribution of 0.95 (valid, so it plans) makes the fake runner fail, with its reason.
  std::string grid_text = two_sequence_grid("/nonexistent");
  grid_text.replace(grid_text.find("[0.2, 0.33]"), 11, "[0.95, 0.2]");
  const std::filesystem::path grid_file = write_text(dir / "grid.yaml", grid_text);
  const Plan plan = make_plan(load_grid(grid_file, catalog()), catalog(), "fake", "test-version");
  write_plan(dir / "sweep", plan);
  execute(dir / "sweep", plan, fake_run);
  const Results results = collect(dir / "sweep");
  ASSERT_GT(results.failed(), 0u);
  write_results(dir / "sweep", results, catalog());
  // A run figure where the plotting would have put it (the fake runner writes no plot.json).
  const std::filesystem::path first = run_dir(dir / "sweep", plan.runs[1]);
  write_text(first / "figure.png", "png");
  write_text(first / "thumb.png", "png");

  ReportOptions options;
  options.grid_file = grid_file;
  options.date = "2026-01-02 03:04:05 UTC";
  const std::filesystem::path page = write_report(dir / "sweep", results, catalog(), options);
  EXPECT_EQ(page, dir / "sweep" / "report.html");
  const std::string html = read_text(page);
  for (const char* text : {"<h2>Table 1", "<h2>Table 2", "<h2>Heatmaps", "<h2>Runs", "<h2>Failures", "<h2>Provenance",
                           "poster_6dof", "boxes_6dof", "test-version", "2026-01-02 03:04:05 UTC",
                           "accumulator.event_contribution: [0.95, 0.2]"}) {
    EXPECT_NE(html.find(text), std::string::npos) << text;
  }
  EXPECT_NE(html.find(sha256_hex(read_text(catalog().file()))), std::string::npos) << "the catalog's hash";
  for (std::size_t i = 0; i < results.records.size(); ++i) {
    if (results.records[i].status == "failed") {
      // HTML-escaped: the fake's reason reads "event_contribution <= 0 or >= 0.9".
      const std::string reason = std::regex_replace(std::regex_replace(results.records[i].reason, std::regex("<"), "&lt;"), std::regex(">"), "&gt;");
      EXPECT_NE(html.find(reason), std::string::npos) << reason;
    }
  }
  EXPECT_NE(html.find("<a href=\"runs/" + plan.runs[1].id + "/figure.png\"><img class=\"thumb\" src=\"runs/" +
                      plan.runs[1].id + "/thumb.png\""),
            std::string::npos);
  // Static and relative: no script, nothing absolute, every target there.
  EXPECT_EQ(html.find("<script"), std::string::npos);
  const std::vector<std::string> refs = references(html);
  EXPECT_GT(refs.size(), 20u);
  for (const std::string& ref : refs) {
    EXPECT_EQ(ref.find(':'), std::string::npos) << ref;
    EXPECT_NE(ref.front(), '/') << ref;
    EXPECT_TRUE(std::filesystem::exists(dir / "sweep" / ref)) << ref;
  }
  // The same inputs give the same page.
  EXPECT_EQ(report_html(dir / "sweep", results, catalog(), options), html);
}

}  // namespace
}  // namespace es::sweep
