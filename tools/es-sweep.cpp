// es-sweep: batch evaluation of accumulator and estimator settings.
//   es-sweep GRID.yaml --out DIR [-j N] [--race]  plan, run and collect in one go (resumable)
//   es-sweep plan GRID.yaml --out DIR [--race]  write DIR/manifest.json
//   es-sweep run DIR [--shard K/N] [-j N]       run one shard of a plan (of a race: of its next round)
//   es-sweep collect DIR                        merge every finished run into DIR/results.csv
//   es-sweep paper DATA_ROOT [--out DIR] [-j N] the paper's Table 1 and Table 2 on DATA_ROOT
//   es-sweep render-twins DATA_ROOT [--duration S]  fill DATA_ROOT with the es-sim twins
//   es-sweep regress SUITE_DIR [--override K=V] [--update-baseline]   the CI regression gate
//   es-sweep info                               this build's version (part of every run key)
// A grid's draws: N runs each cell N times with the frame clock moved (grid.hpp); cells.csv has
// each cell's median with its interval and the best set. A race (race: true | pooled, or --race)
// runs the draws in rounds and drops the cells significantly worse than the best after 3 draws;
// on a cluster, repeat "es-sweep run DIR --shard K/N" over the shards and "es-sweep collect DIR"
// until collect exits 0 (cells.hpp).
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>

#include <CLI/CLI.hpp>

#include "es/core/cli.hpp"
#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/core/python.hpp"
#include "es/core/tool.hpp"
#include "es/io/catalog.hpp"
#include "es/sweep/executor.hpp"
#include "es/sweep/fake_run.hpp"
#include "es/sweep/paper.hpp"
#include "es/sweep/pipeline.hpp"
#include "es/sweep/race.hpp"
#include "es/sweep/regression.hpp"
#include "es/sweep/report.hpp"
#include "es/sweep/results.hpp"
#include "es/sweep/twins.hpp"

namespace {

using namespace es;
using namespace es::sweep;

Runner make_runner(const std::string& name, const io::Catalog& catalog) {
  if (name == "fake") return {name, fake_run};
  if (name == "pipeline") return {name, make_pipeline_run(catalog, default_sim_cache_dir())};
  throw InputError("--runner", 0, name, "pipeline or fake");
}

ExecuteOptions execute_options(int jobs, const std::string& shard) {
  ExecuteOptions options;
  options.jobs = jobs;
  if (!shard.empty()) options.shard = parse_shard(shard);
  options.progress = &std::cerr;
  options.progress_is_terminal = ::isatty(STDERR_FILENO) != 0;
  return options;
}

/// Heatmaps are drawn by Debian's python3-matplotlib; without it the sweep is still complete.
void plot_heatmaps(const std::filesystem::path& dir, const Plan& plan) {
  if (plan.heatmap.size() != 2 || !python_script_unavailable("plot_heatmaps.py").empty()) return;
  if (const int status = run_python_script("plot_heatmaps.py", {dir.string()}); status != 0) {
    std::cerr << "es-sweep: heatmaps not drawn (python/plot_heatmaps.py exit " << status << ")\n";
  }
}

int collect_and_report(const std::filesystem::path& dir, const io::Catalog& catalog, bool plots,
                       const std::filesystem::path& grid_file = {}) {
  const Results results = collect(dir);
  write_results(dir, results, catalog);
  if (plots) plot_heatmaps(dir, results.plan);
  ReportOptions report;
  report.grid_file = grid_file;
  report.draw = plots;
  const std::filesystem::path page = write_report(dir, results, catalog, report);
  const auto best = best_runs(results, results.plan.metric);
  const SweepAnalysis analysis = analyze(results, 0.05, false);
  std::cout << "Best settings by " << results.plan.metric << " (Table 2)\n\n" << settings_table(results, best).markdown()
            << "\nTable 1 for those settings\n\n" << es::eval::table1_markdown(best_scores(results, best), catalog) << "\n"
            << results.records.size() << " runs, " << results.failed() << " failed, " << results.missing()
            << " not finished; " << (dir / "results.csv").string() << ", " << (dir / "cells.csv").string()
            << "\nreport: " << page.string() << "\n";
  if (gives_paper_verdict(results.plan)) {
    std::cout << "\nIs the paper's Table 2 setting in the best set? (" << (dir / "paper_verdict.md").string() << ")\n\n"
              << paper_verdict_table(results, analysis, catalog).markdown();
  }
  if (results.plan.race != RaceMode::off) {
    std::cout << "race (" << to_string(results.plan.race) << "): " << analysis.runs_used << " of the full grid's "
              << analysis.runs_planned << " runs run; "
              << (analysis.race_finished ? std::string("finished")
                                         : "next round: " + std::to_string(analysis.pending.size()) +
                                               " runs (es-sweep run " + dir.string() + ", then collect again)")
              << "\n";
  }
  return results.missing() == 0 ? 0 : kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  return es::run_tool("es-sweep", [&]() -> int {
    CLI::App app{"es-sweep: sweep accumulator and estimator settings over sequences, reproduce the paper, gate regressions"};
    app.require_subcommand(0, 1);
    std::string catalog_file = default_sequences_yaml().string();
    es::add_catalog_flag(app, catalog_file)->capture_default_str();

    std::string grid_file, out_dir, runner_name = "pipeline", shard, data_root;
    int jobs = 1;
    bool no_plots = false, race = false;
    auto add_run_flags = [&](CLI::App* command) {
      command->add_option("-j,--jobs", jobs, "parallel run processes")->check(CLI::PositiveNumber);
      command->add_option("--runner", runner_name,
                          "pipeline (accumulate, estimate, evaluate) or fake (a closed-form stand-in for testing the machinery)")
          ->capture_default_str();
    };
    app.add_option("grid", grid_file, "grid YAML (configs/sweeps/)");
    app.add_option("--out", out_dir, "sweep directory");
    app.add_flag("--no-plots", no_plots, "do not draw heatmaps or run figures");
    app.add_flag("--race", race, "race the draws (F-Race per sequence) unless the grid says race: pooled");
    add_run_flags(&app);

    CLI::App* plan_cmd = app.add_subcommand("plan", "write the manifest of a grid's runs");
    plan_cmd->add_option("grid", grid_file, "grid YAML")->required();
    plan_cmd->add_option("--out", out_dir, "sweep directory")->required();
    plan_cmd->add_option("--runner", runner_name, "pipeline or fake")->capture_default_str();
    plan_cmd->add_flag("--race", race, "race the draws (F-Race per sequence) unless the grid says race: pooled");

    CLI::App* run_cmd = app.add_subcommand("run", "run (one shard of) a planned sweep");
    run_cmd->add_option("dir", out_dir, "sweep directory with manifest.json")->required();
    run_cmd->add_option("--shard", shard, "K/N: the runs whose index is K modulo N (0 <= K < N)");
    run_cmd->add_option("-j,--jobs", jobs, "parallel run processes")->check(CLI::PositiveNumber);

    CLI::App* collect_cmd = app.add_subcommand("collect", "merge the finished runs into results.csv and the tables");
    collect_cmd->add_option("dir", out_dir, "sweep directory")->required();
    collect_cmd->add_flag("--no-plots", no_plots, "do not draw heatmaps or run figures");

    CLI::App* paper_cmd = app.add_subcommand("paper", "Table 1 and Table 2 of the paper on the sequences under DATA_ROOT");
    paper_cmd->add_option("data_root", data_root, "directory of ECD-layout sequences")->required();
    std::size_t paper_draws = kPaperDraws;
    paper_cmd->add_option("--draws", paper_draws, "draws per sequence: Table 1 prints the median [lowest-highest]")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    paper_cmd->add_option("--out", out_dir, "sweep directory (default DATA_ROOT/.es-paper)");
    add_run_flags(paper_cmd);

    double duration_s = 0;
    CLI::App* twins_cmd = app.add_subcommand("render-twins", "render every sequence's es-sim twin into DATA_ROOT");
    twins_cmd->add_option("data_root", data_root, "directory to fill")->required();
    twins_cmd->add_option("--duration", duration_s, "seconds per twin (0: the twin's own)");

    std::string suite_dir;
    std::vector<std::string> overrides;
    bool update_baseline = false;
    CLI::App* regress_cmd = app.add_subcommand("regress", "run the regression suite and compare with its baseline");
    regress_cmd->add_option("suite", suite_dir, "suite directory (suite.yaml, tolerances.yaml, baseline.json)")->required();
    regress_cmd->add_option("--out", out_dir, "where its runs are kept (default: the user cache)");
    regress_cmd->add_option("--override", overrides, "SECTION.KEY=VALUE over the suite's settings");
    regress_cmd->add_flag("--update-baseline", update_baseline, "rewrite baseline.json from this run (explicit only)");
    add_run_flags(regress_cmd);

    CLI::App* info_cmd = app.add_subcommand("info", "this build's version (part of every run key)");

    if (const auto code = es::parse_flags(app, argc, argv)) return *code;
    if (*info_cmd) {
      std::cout << "version " << es_version() << "\n";
      return 0;
    }
    const io::Catalog catalog = io::Catalog::load(catalog_file);
    const auto load = [&] {
      Grid grid = load_grid(grid_file, catalog);
      if (race && grid.race == RaceMode::off) {
        if (grid.draws < kRaceMinimumDraws) throw InputError(grid_file, 0, "--race", "a grid with draws >= 3");
        grid.race = RaceMode::per_sequence;
      }
      return grid;
    };

    if (*plan_cmd) {
      const Plan plan = make_plan(load(), catalog, runner_name);
      write_plan(out_dir, plan);
      std::cout << plan.runs.size() << " runs planned in " << (std::filesystem::path(out_dir) / "manifest.json").string() << "\n";
      return 0;
    }
    if (*run_cmd) {
      const Plan plan = read_plan(out_dir);
      const ExecuteSummary summary =
          execute_round(out_dir, plan, make_runner(plan.runner, catalog).function, execute_options(jobs, shard));
      std::cout << summary.total << (plan.race == RaceMode::off ? " runs in this shard: " : " runs of the race's next round in this shard: ") << summary.ran << " ran, " << summary.skipped
                << " already finished, " << summary.failed << " failed\n";
      return 0;
    }
    if (*collect_cmd) return collect_and_report(out_dir, catalog, !no_plots);
    if (*paper_cmd) {
      PaperOptions options;
      options.out_dir = out_dir;
      options.draws = paper_draws;
      options.execute = execute_options(jobs, "");
      const PaperReport report = reproduce_paper(data_root, catalog, make_runner(runner_name, catalog), options);
      std::cout << render_paper_report(report, catalog);
      return 0;
    }
    if (*twins_cmd) {
      int rendered = 0;
      for (const auto& entry : catalog.sequences()) {
        if (entry.sim_twin.empty()) continue;
        const TwinChoice choice = choose_twin(entry, catalog.file());
        const SequenceRef twin{entry.name, SequenceSource::sim, choice.config, duration_s, entry.sensor};
        const std::filesystem::path cached = materialize_sim_twin(twin, default_sim_cache_dir());
        const std::filesystem::path link = std::filesystem::path(data_root) / entry.name;
        std::filesystem::create_directories(data_root);
        std::error_code ec;
        std::filesystem::remove(link, ec);
        std::filesystem::create_directory_symlink(cached, link);
        std::cout << link.string() << " -> " << cached.string() << "  (" << choice.config.filename().string() << ", "
                  << (choice.fallback ? "analytic motion: the shared data is absent" : choice.motion + " motion") << ")\n";
        ++rendered;
      }
      std::cout << rendered << " twins in " << data_root << "\n";
      return 0;
    }
    if (*regress_cmd) {
      RegressionOptions options;
      options.suite_dir = suite_dir;
      options.work_dir = out_dir.empty() ? user_cache_dir() / "regression" : std::filesystem::path(out_dir);
      options.overrides = overrides;
      options.update_baseline = update_baseline;
      options.execute = execute_options(jobs, "");
      const RegressionReport report = run_regression(options, catalog, make_runner(runner_name, catalog));
      std::cout << report.table.markdown();
      if (report.baseline_written) std::cout << "baseline written: " << (std::filesystem::path(suite_dir) / "baseline.json").string() << "\n";
      std::cout << (report.regressed ? "REGRESSION\n" : "no regression\n");
      return report.regressed ? kExitFailure : 0;
    }
    if (grid_file.empty() || out_dir.empty()) {
      std::cerr << app.help();
      return kExitInputError;
    }
    const Plan plan = make_plan(load(), catalog, runner_name);
    write_plan(out_dir, plan);
    const SweepProgress progress = execute_sweep(out_dir, plan, make_runner(runner_name, catalog).function, execute_options(jobs, ""));
    std::cerr << "es-sweep: " << progress.analysis.runs_finished << " of " << plan.runs.size() << " runs finished ("
              << progress.ran << " ran now, in " << progress.rounds << (plan.race == RaceMode::off ? " pass" : " rounds")
              << "), " << progress.failed << " failed\n";
    return collect_and_report(out_dir, catalog, !no_plots, grid_file);
  });
}
