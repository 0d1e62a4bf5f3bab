#include "es/sweep/results.hpp"

#include <algorithm>
#include <set>

#include "es/core/atomic_file.hpp"

namespace es::sweep {
namespace {

std::string setting_text(const nlohmann::json& value) {
  return value.is_string() ? value.get<std::string>() : value.dump();
}

std::string metric_cell(const RunRecord& record, const std::string& name, const char* format) {
  const auto it = record.metrics.find(name);
  return it == record.metrics.end() ? "" : format_number(format, it->second);
}

}  // namespace

std::size_t Results::missing() const {
  return static_cast<std::size_t>(std::count_if(records.begin(), records.end(), [](const RunRecord& r) { return r.status == "missing"; }));
}

std::size_t Results::failed() const {
  return static_cast<std::size_t>(std::count_if(records.begin(), records.end(), [](const RunRecord& r) { return r.status == "failed"; }));
}

Results collect(const std::filesystem::path& sweep_dir, const Plan& plan) {
  Results results;
  results.plan = plan;
  std::set<std::string> others;
  for (const auto& run : plan.runs) {
    std::optional<RunRecord> record = read_record(run_dir(sweep_dir, run), run.key);
    if (!record) record = RunRecord{run.key, run.id, "missing", "not run yet", {}, 0};
    for (const auto& [name, value] : record->metrics) {
      if (name != kPositionMetric && name != kYawMetric) others.insert(name);
    }
    results.records.push_back(*record);
  }
  results.metric_names = {kPositionMetric, kYawMetric};
  results.metric_names.insert(results.metric_names.end(), others.begin(), others.end());
  return results;
}

Results collect(const std::filesystem::path& sweep_dir) { return collect(sweep_dir, read_plan(sweep_dir)); }

TextTable results_table(const Results& results) {
  TextTable table;
  table.header.push_back("sequence");
  for (const auto& key : results.plan.swept_keys) table.header.push_back(key);
  table.header.push_back("status");
  for (const auto& name : results.metric_names) table.header.push_back(name);
  for (const char* column : {"reason", "run_id", "wall_s"}) table.header.push_back(column);
  for (std::size_t i = 0; i < results.records.size(); ++i) {
    const RunSpec& run = results.plan.runs[i];
    const RunRecord& record = results.records[i];
    std::vector<std::string> row{run.sequence.name};
    for (const auto& [key, value] : run.swept) row.push_back(value);
    row.push_back(record.status);
    for (const auto& name : results.metric_names) row.push_back(metric_cell(record, name, "%.6g"));
    row.push_back(record.reason);
    row.push_back(run.id);
    row.push_back(format_number("%.3f", record.wall_s));
    table.rows.push_back(std::move(row));
  }
  return table;
}

std::vector<BestRun> best_runs(const Results& results, const std::string& metric) {
  std::vector<BestRun> best;
  for (std::size_t i = 0; i < results.records.size(); ++i) {
    const RunRecord& record = results.records[i];
    const std::string& sequence = results.plan.runs[i].sequence.name;
    auto it = std::find_if(best.begin(), best.end(), [&](const BestRun& b) { return b.sequence == sequence; });
    const auto value = record.metrics.find(metric);
    if (record.status != "ok" || value == record.metrics.end()) continue;
    if (it == best.end()) {
      best.push_back({sequence, i});
    } else if (value->second < results.records[it->index].metrics.at(metric)) {
      it->index = i;
    }
  }
  // Sequences in the order they first appear in the plan, whichever run won.
  std::vector<std::string> order;
  for (const auto& run : results.plan.runs) {
    if (std::find(order.begin(), order.end(), run.sequence.name) == order.end()) order.push_back(run.sequence.name);
  }
  std::sort(best.begin(), best.end(), [&](const BestRun& a, const BestRun& b) {
    return std::find(order.begin(), order.end(), a.sequence) < std::find(order.begin(), order.end(), b.sequence);
  });
  return best;
}

TextTable settings_table(const Results& results, const std::vector<BestRun>& best) {
  std::set<std::string> accumulator_keys;
  std::vector<std::string> vio_keys;
  for (const auto& b : best) {
    for (const auto& [key, value] : results.plan.runs[b.index].settings.at("accumulator").items()) accumulator_keys.insert(key);
  }
  for (const auto& key : results.plan.swept_keys) {
    if (key.rfind("vio.", 0) == 0) vio_keys.push_back(key.substr(4));
  }
  TextTable table;
  table.header.push_back("sequence");
  for (const auto& key : accumulator_keys) table.header.push_back(key);
  for (const auto& key : vio_keys) table.header.push_back("vio." + key);
  for (const auto& b : best) {
    const nlohmann::json& settings = results.plan.runs[b.index].settings;
    std::vector<std::string> row{b.sequence};
    for (const auto& key : accumulator_keys) {
      row.push_back(settings.at("accumulator").contains(key) ? setting_text(settings.at("accumulator").at(key)) : "");
    }
    for (const auto& key : vio_keys) {
      row.push_back(settings.at("vio").contains(key) ? setting_text(settings.at("vio").at(key)) : "(default)");
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

std::vector<eval::SequenceScore> best_scores(const Results& results, const std::vector<BestRun>& best) {
  std::vector<eval::SequenceScore> scores;
  for (const auto& b : best) {
    const RunRecord& record = results.records[b.index];
    const auto position = record.metrics.find(kPositionMetric);
    const auto yaw = record.metrics.find(kYawMetric);
    if (position == record.metrics.end() || yaw == record.metrics.end()) continue;
    scores.push_back({b.sequence, position->second, yaw->second});
  }
  return scores;
}

void write_results(const std::filesystem::path& sweep_dir, const Results& results, const io::Catalog& catalog) {
  write_file_atomic(sweep_dir / "results.csv", results_table(results).csv());
  const std::vector<BestRun> best = best_runs(results, results.plan.metric);
  const std::vector<eval::SequenceScore> scores = best_scores(results, best);
  const TextTable table2 = settings_table(results, best);
  write_file_atomic(sweep_dir / "best_table1.md", eval::table1_markdown(scores, catalog));
  write_file_atomic(sweep_dir / "best_table1.csv", eval::table1_csv(scores, catalog));
  write_file_atomic(sweep_dir / "best_table2.md", table2.markdown());
  write_file_atomic(sweep_dir / "best_table2.csv", table2.csv());
}

}  // namespace es::sweep
