// es-realism: how close the es-sim twins are to real DAVIS240C events. For each case of
// configs/realism.yaml it renders the twin around the time of a real event window of the shared
// data and prints the window figures side by side (event rate, events per active pixel, active
// fraction, pixel-weighted region size, ON share); --out writes realism.md, realism.json and one
// PNG per case (real frame | twin frame). Exit 1 when --check is given and a case misses its target.
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "es/core/cli.hpp"
#include "es/core/atomic_file.hpp"
#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/core/tool.hpp"
#include "es/realism/realism.hpp"

int main(int argc, char** argv) {
  return es::run_tool("es-realism", [&]() {
    CLI::App app{"Compare es-sim twins with real ECD event windows (figures and pictures side by side)"};
    std::string cases_path = (es::configs_dir() / "realism.yaml").string(), out_dir, only;
    bool check = false;
    es::add_realism_case_flags(app, cases_path, only);
    app.add_option("--out", out_dir, "directory for realism.md, realism.json and the pictures");
    app.add_flag("--check", check, "exit 1 when a case with targets misses them");
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;
    const es::realism::RealismCases cases = es::realism::load_realism_cases(cases_path);
    std::vector<es::realism::RealismResult> results;
    bool pass = true;
    for (const auto& which : es::realism::selected_cases(cases, only)) {
      results.push_back(es::realism::run_realism_case(cases, which));
      pass = pass && results.back().pass;
      if (!out_dir.empty()) {
        std::filesystem::create_directories(out_dir);
        const std::string png = (std::filesystem::path(out_dir) / (which.sample + ".png")).string();
        if (!cv::imwrite(png, results.back().picture)) throw std::runtime_error("cannot write " + png);
      }
    }
    const std::string markdown = es::realism::realism_markdown(results, cases);
    std::cout << markdown;
    if (!out_dir.empty()) {
      es::write_file_atomic(std::filesystem::path(out_dir) / "realism.md", markdown);
      es::write_file_atomic(std::filesystem::path(out_dir) / "realism.json", es::realism::realism_json(results, cases));
    }
    return check && !pass ? 1 : 0;
  });
}
