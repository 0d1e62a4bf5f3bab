#include "es/sweep/regression.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <optional>

#include "es/core/atomic_file.hpp"
#include "es/core/error.hpp"
#include "es/io/yaml.hpp"
#include "es/sweep/cells.hpp"
#include "es/sweep/results.hpp"
#include "es/sweep/statistics.hpp"

namespace es::sweep {
namespace {

using nlohmann::json;

struct Tolerance {
  double absolute = 0;
  double relative = 0;
};

std::map<std::string, Tolerance> load_tolerances(const std::filesystem::path& file) {
  const YAML::Node root = io::load_yaml_file(file);
  if (!root.IsMap()) throw InputError(file.string(), "expected a map: metric -> {absolute, relative}");
  std::map<std::string, Tolerance> tolerances;
  for (const auto& entry : root) {
    io::yaml_check_keys(file.string(), entry.second, {"absolute", "relative"}, entry.first.as<std::string>());
    Tolerance t;
    t.absolute = io::yaml_get_or<double>(file.string(), entry.second, "absolute", 0.0);
    t.relative = io::yaml_get_or<double>(file.string(), entry.second, "relative", 0.0);
    if (t.absolute < 0 || t.relative < 0) io::yaml_fail(file.string(), entry.second, entry.first.as<std::string>(), "tolerances >= 0");
    tolerances[entry.first.as<std::string>()] = t;
  }
  if (tolerances.empty()) throw InputError(file.string(), "expected at least one metric with tolerances");
  return tolerances;
}

std::string run_label(const RunSpec& run) {
  std::string label = run.sequence.name;
  for (const auto& [key, value] : run.swept) label += " " + key + "=" + value;
  return label;
}

}  // namespace

void apply_override(YAML::Node& grid_root, const std::string& assignment) {
  const auto equals = assignment.find('=');
  const auto dot = assignment.find('.');
  if (equals == std::string::npos || dot == std::string::npos || dot > equals || equals + 1 == assignment.size()) {
    throw InputError("--override", 0, assignment, "SECTION.KEY=VALUE, e.g. accumulator.event_contribution=0.01");
  }
  const std::string section = assignment.substr(0, dot);
  if (section != "accumulator" && section != "vio") {
    throw InputError("--override", 0, assignment, "a key under accumulator. or vio.");
  }
  grid_root["base"][section][assignment.substr(dot + 1, equals - dot - 1)] = assignment.substr(equals + 1);
}

namespace {

/// A baseline entry: the median over the draws and its interval; an old single-run baseline's
/// number is all three.
struct BaselineValue {
  double median = 0, low = 0, high = 0;
};

std::optional<BaselineValue> baseline_value(const json& entry, const std::string& metric) {
  if (!entry.contains(metric)) return std::nullopt;
  const json& v = entry.at(metric);
  if (v.is_number()) return BaselineValue{v.get<double>(), v.get<double>(), v.get<double>()};
  if (v.is_object() && v.contains("median") && v.contains("low") && v.contains("high")) {
    return BaselineValue{v.at("median").get<double>(), v.at("low").get<double>(), v.at("high").get<double>()};
  }
  return std::nullopt;
}

/// A cell's median and interval of `metric` over its draws, and whether every draw finished ok.
struct CellValue {
  double median = 0;
  Interval interval;
  bool all_ok = true;
  std::string failure;
};

CellValue cell_value(const Results& results, const CellSummary& cell, const std::string& metric) {
  CellValue value;
  std::vector<double> values;
  for (const std::size_t r : cell.runs) {
    const RunRecord& record = results.records[r];
    const auto it = record.metrics.find(metric);
    if (record.status != "ok" || it == record.metrics.end()) {
      value.all_ok = false;
      if (value.failure.empty()) value.failure = "draw " + std::to_string(results.plan.runs[r].draw) + " " + record.status + ": " + record.reason;
      values.push_back(std::numeric_limits<double>::infinity());
      continue;
    }
    values.push_back(it->second);
  }
  value.median = median_of(values);
  value.interval = bootstrap_median_interval(values);
  return value;
}

}  // namespace

RegressionReport run_regression(const RegressionOptions& options, const io::Catalog& catalog,
                                const Runner& runner) {
  const std::filesystem::path suite_file = options.suite_dir / "suite.yaml";
  const std::filesystem::path baseline_file = options.suite_dir / "baseline.json";
  YAML::Node root = io::load_yaml_file(suite_file);
  for (const auto& assignment : options.overrides) apply_override(root, assignment);
  const Grid grid = parse_grid(root, suite_file, catalog);
  const std::map<std::string, Tolerance> tolerances = load_tolerances(options.suite_dir / "tolerances.yaml");

  const Plan plan = make_plan(grid, catalog, runner.name);
  write_plan(options.work_dir, plan);
  execute(options.work_dir, plan, runner.function, options.execute);
  const Results results = collect(options.work_dir, plan);
  write_results(options.work_dir, results, catalog);

  RegressionReport report;
  report.runs = plan.runs.size();
  report.table.header = {"run", "metric", "baseline", "value", "limit", "verdict"};
  // Each cell over its draws: the gate compares medians with the baseline's interval of the median.
  const SweepAnalysis analysis = analyze(results, 0.05, false);
  if (options.update_baseline) {
    json baseline = json::object();
    for (const CellSummary& cell : analysis.cells) {
      const std::string label = run_label(plan.runs[cell.runs.front()]);
      json metrics = json::object();
      for (const auto& [name, tolerance] : tolerances) {
        const CellValue value = cell_value(results, cell, name);
        if (!value.all_ok) throw std::runtime_error("cannot write a baseline: run " + label + " " + value.failure);
        metrics[name] = {{"median", value.median}, {"low", value.interval.low}, {"high", value.interval.high},
                         {"draws", cell.runs.size()}};
      }
      baseline[label] = metrics;
    }
    write_file_atomic(baseline_file, baseline.dump(1) + "\n");
    report.baseline_written = true;
  }

  json baseline;
  std::ifstream in(baseline_file);
  if (!in) throw InputError(baseline_file.string(), "no baseline; write one with --update-baseline");
  try {
    baseline = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(baseline_file.string(), std::string("not valid JSON: ") + e.what());
  }

  for (const CellSummary& cell : analysis.cells) {
    const std::string label = run_label(plan.runs[cell.runs.front()]);
    if (!baseline.contains(label)) {
      report.table.rows.push_back({label, "", "", "", "", "REGRESSION: not in the baseline"});
      report.regressed = true;
      continue;
    }
    for (const auto& [name, tolerance] : tolerances) {
      const CellValue value = cell_value(results, cell, name);
      if (!value.all_ok) {
        report.table.rows.push_back({label, name, "", "", "", "REGRESSION: " + value.failure});
        report.regressed = true;
        continue;
      }
      const std::optional<BaselineValue> reference = baseline_value(baseline[label], name);
      if (!reference) {
        report.table.rows.push_back({label, name, "", "", "", "REGRESSION: metric missing"});
        report.regressed = true;
        continue;
      }
      // Out of the baseline's interval of the median by more than the tolerance.
      const double limit = reference->high + std::max(tolerance.absolute, tolerance.relative * std::abs(reference->high));
      const double floor = reference->low - std::max(tolerance.absolute, tolerance.relative * std::abs(reference->low));
      std::string verdict = "ok";
      if (!(value.median <= limit)) {  // NaN regresses too
        verdict = "REGRESSION";
        report.regressed = true;
      } else if (value.median < floor) {
        verdict = "improved (update the baseline?)";
      }
      report.table.rows.push_back({label, name,
                                   format_number("%.4f", reference->median) + " [" + format_number("%.4f", reference->low) +
                                       ", " + format_number("%.4f", reference->high) + "]",
                                   format_number("%.4f", value.median), format_number("%.4f", limit), verdict});
    }
  }
  return report;
}

}  // namespace es::sweep
