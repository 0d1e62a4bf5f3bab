// es-eval: scores an estimated trajectory against ground truth with the paper's protocol, and
// renders the paper's Tables 1 and 2. One mode per run; each mode is one library call and printing.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "es/core/cli.hpp"
#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/core/tool.hpp"
#include "es/eval/evaluate.hpp"
#include "es/eval/plot.hpp"
#include "es/eval/tables.hpp"
#include "es/io/dataset.hpp"
#include "es/io/catalog.hpp"
#include "es/io/tum.hpp"
#include "es/sweep/paper.hpp"
#include "es/sweep/pipeline.hpp"

namespace {

struct PairFlags {
  std::string groundtruth, estimate;
  std::vector<double> window;
  int first_frames = 0;
  std::string align;
  double max_dt_s = 0;
  std::vector<double> relative_lengths;
  double time_bin_s = 0;
  bool json = false, csv = false, pairs = false;
  std::string plot, vio_json, states, name;
};

void print_human(const es::eval::EvalResult& r) {
  std::printf("matched poses:            %d (alignment on %d, %s)\n", r.matched_poses, r.aligned_poses,
              es::eval::to_string(r.method).c_str());
  std::printf("trajectory length:        %.3f m\n", r.trajectory_length_m);
  std::printf("mean position error:      %.4f %%  (%.4f m)\n", r.mean_position_error_pct, r.mean_position_error_m);
  std::printf("mean yaw error:           %.4f deg/m  (%.4f deg)\n", r.mean_yaw_error_deg_per_m, r.mean_yaw_error_deg);
  std::printf("ATE RMSE:                 %.4f m\n", r.ate_rmse_m);
  std::printf("mean rotation error:      %.4f deg\n", r.mean_rotation_error_deg);
  const auto& a = r.alignment;
  std::printf("alignment: s = %.6f, t = [%.6f %.6f %.6f]\n", a.s, a.t.x(), a.t.y(), a.t.z());
  for (int row = 0; row < 3; ++row) std::printf("  R = [% .6f % .6f % .6f]\n", a.R(row, 0), a.R(row, 1), a.R(row, 2));
  std::printf("relative errors:\n  length_m  count  mean_m  median_m  mean_pct  mean_yaw_deg\n");
  for (const auto& s : r.relative) {
    std::printf("  %8.3f  %5d  %.4f  %.4f  %.4f  %.4f\n", s.length_m, s.count, s.mean_translation_m,
                s.median_translation_m, s.mean_translation_pct, s.mean_yaw_deg);
  }
  if (r.time_bins.empty()) return;
  std::printf("by time (s after the first ground-truth stamp):\n  start_s  end_s  pairs  mean_position_m  mean_yaw_deg  speed_ratio\n");
  for (const auto& b : r.time_bins) {
    std::printf("  %7.2f  %5.2f  %5d  %15.4f  %12.4f  %13.4f\n", b.start_s, b.end_s, b.pairs, b.mean_position_error_m,
                b.mean_yaw_error_deg, b.speed_ratio);
  }
}

/// A TUM file, or a sequence's ground truth (directory, .zip or .bag); no pose is an InputError.
es::Trajectory read_trajectory(const std::string& path) { return es::io::read_trajectory(path); }

int run_pair(const PairFlags& f, const es::io::Catalog& catalog) {
  if (f.groundtruth.empty() || f.estimate.empty()) {
    throw es::InputError("command line", "--groundtruth and --estimate are both required (or use --table1/--table2)");
  }
  es::eval::EvalOptions options = es::eval::options_from_catalog(catalog);
  if (!f.window.empty()) {
    if (!(f.window[0] <= f.window[1])) {
      throw es::InputError("command line", "--align-window T0 T1 needs T0 <= T1");
    }
    options.subset = es::eval::EvalOptions::Subset::Window;
    options.window_start_s = f.window[0];
    options.window_end_s = f.window[1];
  }
  if (f.first_frames > 0) {
    options.subset = es::eval::EvalOptions::Subset::FirstFrames;
    options.first_frames = f.first_frames;
  }
  if (!f.align.empty()) options.method = es::eval::parse_align_method(f.align);
  if (f.max_dt_s > 0) options.max_dt_s = f.max_dt_s;
  options.relative_lengths_m = f.relative_lengths;
  options.keep_pair_errors = f.pairs;
  options.time_bin_s = f.time_bin_s;

  const es::Trajectory groundtruth = read_trajectory(f.groundtruth);
  const es::Trajectory estimate = read_trajectory(f.estimate);
  es::eval::require_overlap(groundtruth, estimate, f.estimate);
  es::eval::PlotInfo info = es::eval::plot_info_for(std::filesystem::path(f.groundtruth).parent_path(), catalog);
  if (!f.name.empty()) info.name = f.name;
  if (!f.vio_json.empty()) info.restarts = es::eval::read_vio_json_restarts(f.vio_json);
  if (!f.states.empty() && f.vio_json.empty()) info.restarts = es::eval::read_states_restarts(f.states);
  const es::eval::EvalResult result = es::eval::evaluate(groundtruth, estimate, options);
  if (f.json) {
    std::cout << es::eval::to_json(result).dump(2) << "\n";
  } else if (f.csv) {
    std::cout << es::eval::csv_header() << "\n" << es::eval::csv_row(result) << "\n";
  } else {
    print_human(result);
  }
  if (!f.plot.empty()) {
    const auto series = es::eval::plot_series(groundtruth, estimate, options, info);
    for (const auto& file : es::eval::draw_plots(series, f.plot)) std::cerr << "es-eval: wrote " << file.string() << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Score a TUM trajectory against ground truth (the paper's protocol), or print Tables 1 and 2"};
  PairFlags pair;
  std::string sequences_yaml = es::default_sequences_yaml().string();
  std::string table1_csv;
  bool table2 = false, markdown = false, csv_table = false;
  std::string paper_root, paper_out;
  int paper_jobs = 1;
  std::size_t paper_draws = es::sweep::kPaperDraws;

  app.add_option("--groundtruth,-g", pair.groundtruth, "ground-truth TUM file");
  app.add_option("--estimate,-e", pair.estimate, "estimated TUM file");
  auto* window = app.add_option("--align-window", pair.window,
                                "align on pairs T0..T1 s after the first ground-truth stamp (default from "
                                "sequences.yaml: 3 8)")
                     ->expected(2);
  auto* first = app.add_option("--align-first-frames", pair.first_frames, "align on the first N pairs instead")
                    ->check(CLI::PositiveNumber);
  window->excludes(first);
  app.add_option("--align", pair.align, "se3 (default), sim3, posyaw or none")
      ->check(CLI::IsMember({"se3", "sim3", "posyaw", "none"}));
  app.add_option("--max-dt", pair.max_dt_s, "association tolerance, s (default 0.02)")->check(CLI::PositiveNumber);
  app.add_option("--relative-lengths", pair.relative_lengths,
                 "sub-trajectory lengths (m) for relative errors (default 10..50% of the length)")
      ->delimiter(',');
  app.add_option("--time-bins", pair.time_bin_s,
                 "also score by time, in bins of S seconds: mean position and yaw error, and the estimate's speed "
                 "over the truth's there (its displacements over 0.5 s against the truth's; above 1: it moves too far)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--json", pair.json, "print JSON");
  app.add_flag("--pairs", pair.pairs, "with --json: include the per-pair errors");
  app.add_option("--plot", pair.plot,
                 "draw the aligned trajectory, the errors over time and the relative errors: OUT.png (one "
                 "figure) or a directory (trajectory.png, errors.png, relative.png)");
  app.add_option("--vio-json", pair.vio_json, "with --plot: es-vio's --json output, to mark its restarts");
  app.add_option("--states", pair.states, "with --plot: es-vio's --states CSV, to mark its restarts (gaps)");
  app.add_option("--name", pair.name, "with --plot: the sequence name in titles (default: the ground truth's directory)");
  es::add_catalog_flag(app, sequences_yaml);
  app.add_option("--table1", table1_csv,
                 "print Table 1 from a results CSV (sequence,mean_position_error_pct,mean_yaw_error_deg_per_m)");
  app.add_flag("--table2", table2, "print Table 2 (accumulator settings) from the catalog");
  app.add_option("--paper", paper_root,
                 "reproduce the paper: run every sequences.yaml sequence found under DATA_ROOT (ECD layout) with "
                 "its Table 2 settings, print Table 1 beside the paper's columns, and Table 2");
  app.add_option("--paper-out", paper_out, "with --paper: the sweep directory (default DATA_ROOT/.es-paper)");
  app.add_option("-j,--jobs", paper_jobs, "with --paper: parallel run processes")->check(CLI::PositiveNumber);
  app.add_option("--draws", paper_draws, "with --paper: draws per sequence; Table 1 prints the median [lowest-highest]")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_flag("--markdown", markdown, "tables as Markdown (default)");
  app.add_flag("--csv", csv_table, "CSV output: one header and row for a pair, or the table as CSV");
  if (const auto code = es::parse_flags(app, argc, argv)) return *code;

  return es::run_tool("es-eval", [&] {
    const es::io::Catalog catalog = es::io::Catalog::load(sequences_yaml);
    const bool as_csv = csv_table && !markdown;
    if (!paper_root.empty()) {
      // The same cached, resumable machinery as es-sweep paper: finished runs are reused.
      es::sweep::PaperOptions options;
      options.out_dir = paper_out;
      options.execute.jobs = paper_jobs;
      options.draws = paper_draws;
      options.execute.progress = &std::cerr;
      options.execute.progress_is_terminal = ::isatty(STDERR_FILENO) != 0;
      const es::sweep::Runner runner{"pipeline",
                                     es::sweep::make_pipeline_run(catalog, es::sweep::default_sim_cache_dir())};
      const auto report = es::sweep::reproduce_paper(paper_root, catalog, runner, options);
      std::cout << es::sweep::render_paper_report(report, catalog);
      return 0;
    }
    if (!table1_csv.empty()) {
      const auto scores = es::eval::read_scores_csv(table1_csv, catalog);
      std::cout << (as_csv ? es::eval::table1_csv(scores, catalog) : es::eval::table1_markdown(scores, catalog));
      return 0;
    }
    if (table2) {
      std::cout << (as_csv ? es::eval::table2_csv(catalog) : es::eval::table2_markdown(catalog));
      return 0;
    }
    pair.csv = csv_table;
    return run_pair(pair, catalog);
  });
}
