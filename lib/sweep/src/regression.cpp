#include "es/sweep/regression.hpp"

#include <cmath>
#include <fstream>

#include "es/core/atomic_file.hpp"
#include "es/core/error.hpp"
#include "es/io/yaml.hpp"
#include "es/sweep/results.hpp"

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
  if (options.update_baseline) {
    json baseline = json::object();
    for (std::size_t i = 0; i < plan.runs.size(); ++i) {
      const RunRecord& record = results.records[i];
      if (record.status != "ok") {
        throw std::runtime_error("cannot write a baseline: run " + run_label(plan.runs[i]) + " " + record.status + ": " +
                                 record.reason);
      }
      json metrics = json::object();
      for (const auto& [name, tolerance] : tolerances) metrics[name] = record.metrics.at(name);
      baseline[run_label(plan.runs[i])] = metrics;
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

  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    const std::string label = run_label(plan.runs[i]);
    const RunRecord& record = results.records[i];
    if (!baseline.contains(label)) {
      report.table.rows.push_back({label, "", "", "", "", "REGRESSION: not in the baseline"});
      report.regressed = true;
      continue;
    }
    if (record.status != "ok") {
      report.table.rows.push_back({label, "", "", "", "", "REGRESSION: run " + record.status + ": " + record.reason});
      report.regressed = true;
      continue;
    }
    for (const auto& [name, tolerance] : tolerances) {
      const auto value = record.metrics.find(name);
      if (!baseline[label].contains(name) || value == record.metrics.end()) {
        report.table.rows.push_back({label, name, "", "", "", "REGRESSION: metric missing"});
        report.regressed = true;
        continue;
      }
      const double reference = baseline[label][name].get<double>();
      const double margin = std::max(tolerance.absolute, tolerance.relative * std::abs(reference));
      const double limit = reference + margin;
      std::string verdict = "ok";
      if (!(value->second <= limit)) {  // NaN regresses too
        verdict = "REGRESSION";
        report.regressed = true;
      } else if (value->second < reference - margin) {
        verdict = "improved (update the baseline?)";
      }
      report.table.rows.push_back({label, name, format_number("%.4f", reference), format_number("%.4f", value->second),
                                   format_number("%.4f", limit), verdict});
    }
  }
  return report;
}

}  // namespace es::sweep
