#include "es/sweep/cells.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace es::sweep {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

bool finished(const RunRecord& record) { return record.status == "ok" || record.status == "failed"; }

std::optional<double> value_of(const RunRecord& record, const std::string& metric) {
  const auto it = record.metrics.find(metric);
  if (record.status != "ok" || it == record.metrics.end() || !std::isfinite(it->second)) return std::nullopt;
  return it->second;
}

/// A group raced (or compared) together: the cells of one sequence, or with pooling the same cell
/// of every sequence taken as one (its blocks are every sequence's draws).
struct Group {
  std::vector<std::vector<std::size_t>> members;  ///< per raced cell: its CellSummary indices (one per sequence pooled)
};

struct GroupOutcome {
  std::vector<bool> alive;
  std::size_t draws_tested = 0;  ///< the draws the last test saw (a race: the survivors' draws)
  bool done = true;              ///< no round of this group is left
  std::optional<BestSet> last;  ///< the last test, over the alive cells (indices into `tested`)
  std::vector<std::size_t> tested;
};

/// Races (or, without racing, compares once over all draws) one group.
GroupOutcome run_group(const Group& group, std::vector<CellSummary>& cells, const Results& results, bool race,
                       double alpha, BestBy by, std::vector<std::size_t>& pending, bool& finished_all) {
  const Plan& plan = results.plan;
  const std::size_t n = plan.draws;
  GroupOutcome outcome;
  outcome.alive.assign(group.members.size(), true);
  // The blocks of an alive cell for draws [0, k): sequence by sequence, draw by draw.
  auto blocks_of = [&](std::size_t member, std::size_t k) {
    CellBlocks blocks;
    for (const std::size_t c : group.members[member]) {
      for (std::size_t d = 0; d < k; ++d) blocks.push_back(value_of(results.records[cells[c].runs[d]], plan.metric));
    }
    return blocks;
  };
  auto test = [&](std::size_t k) {
    std::vector<CellBlocks> compared;
    outcome.tested.clear();
    for (std::size_t m = 0; m < group.members.size(); ++m) {
      if (!outcome.alive[m]) continue;
      compared.push_back(blocks_of(m, k));
      outcome.tested.push_back(m);
    }
    outcome.last = best_set(compared, alpha, by);
    outcome.draws_tested = k;
  };
  if (!race) {
    for (std::size_t m = 0; m < group.members.size(); ++m) {
      for (const std::size_t c : group.members[m]) {
        for (const std::size_t r : cells[c].runs) {
          if (!finished(results.records[r])) pending.push_back(r);
        }
      }
    }
    test(n);
    return outcome;
  }
  // Dropped cells keep the draws they had when dropped (set below); survivors have draws_tested.
  std::size_t k = std::min(kRaceMinimumDraws, n);
  while (true) {
    std::vector<std::size_t> round;
    for (std::size_t m = 0; m < group.members.size(); ++m) {
      if (!outcome.alive[m]) continue;
      for (const std::size_t c : group.members[m]) {
        for (std::size_t d = 0; d < k; ++d) {
          if (!finished(results.records[cells[c].runs[d]])) round.push_back(cells[c].runs[d]);
        }
      }
    }
    if (!round.empty()) {
      pending.insert(pending.end(), round.begin(), round.end());
      finished_all = false;
      outcome.done = false;
      if (k > std::min(kRaceMinimumDraws, n)) test(k - 1);  // where the race stands: the last complete round
      return outcome;
    }
    test(k);
    for (std::size_t i = 0; i < outcome.tested.size(); ++i) {
      if (outcome.last->in_set[i]) continue;
      const std::size_t m = outcome.tested[i];
      outcome.alive[m] = false;
      for (const std::size_t c : group.members[m]) cells[c].eliminated_after = k;
    }
    const auto survivors = std::count(outcome.alive.begin(), outcome.alive.end(), true);
    if (survivors <= 1 || k >= n) return outcome;
    ++k;
  }
}

/// The cell's figures over its first `draws` draws (a race's cell: the draws it ran in the race).
void summarize(CellSummary& cell, const Results& results, bool intervals, std::size_t draws) {
  std::vector<double> metric, yaw;
  cell.draws = 0;
  cell.metric_values.clear();
  for (std::size_t d = 0; d < std::min(draws, cell.runs.size()); ++d) {
    const RunRecord& record = results.records[cell.runs[d]];
    if (!finished(record)) continue;
    ++cell.draws;
    const auto m = value_of(record, results.plan.metric);
    const auto y = value_of(record, kYawMetric);
    metric.push_back(m ? *m : kInfinity);
    yaw.push_back(y ? *y : kInfinity);
    if (m) cell.metric_values.push_back(*m);
  }
  cell.metric_median = median_of(metric);
  cell.yaw_median = median_of(yaw);
  if (!intervals) return;
  cell.metric_ci = bootstrap_median_interval(metric);
  cell.yaw_ci = bootstrap_median_interval(yaw);
}

std::string number(double value) {
  if (std::isnan(value)) return "";
  if (std::isinf(value)) return "inf";
  return format_number("%.6g", value);
}

}  // namespace

std::string cell_label(const CellSummary& cell) {
  std::string label;
  for (const auto& [key, value] : cell.swept) label += (label.empty() ? "" : ", ") + key + "=" + value;
  return label.empty() ? "(one cell)" : label;
}

SweepAnalysis analyze(const Results& results, double alpha, bool intervals) {
  const Plan& plan = results.plan;
  SweepAnalysis analysis;
  analysis.runs_planned = plan.runs.size();
  std::map<std::pair<std::string, std::size_t>, std::size_t> index;
  std::vector<std::string> sequences;
  for (const RunSpec& run : plan.runs) {
    const auto key = std::make_pair(run.sequence.name, run.cell);
    auto it = index.find(key);
    if (it == index.end()) {
      if (std::find(sequences.begin(), sequences.end(), run.sequence.name) == sequences.end()) sequences.push_back(run.sequence.name);
      CellSummary cell;
      cell.sequence = run.sequence.name;
      cell.cell = run.cell;
      cell.swept = run.swept;
      cell.runs.assign(plan.draws, 0);
      it = index.emplace(key, analysis.cells.size()).first;
      analysis.cells.push_back(std::move(cell));
    }
    analysis.cells[it->second].runs.at(run.draw) = run.index;
    if (finished(results.records[run.index])) ++analysis.runs_finished;
    if (plan.race == RaceMode::off && finished(results.records[run.index])) ++analysis.runs_used;
  }
  // Sequence by sequence, cell by cell, whatever the plan's order.
  std::stable_sort(analysis.cells.begin(), analysis.cells.end(), [&](const CellSummary& a, const CellSummary& b) {
    const auto sa = std::find(sequences.begin(), sequences.end(), a.sequence), sb = std::find(sequences.begin(), sequences.end(), b.sequence);
    return sa != sb ? sa < sb : a.cell < b.cell;
  });

  std::vector<Group> groups;
  if (plan.race == RaceMode::pooled) {
    Group all;
    std::map<std::size_t, std::size_t> member_of_cell;
    for (std::size_t c = 0; c < analysis.cells.size(); ++c) {
      const auto [it, added] = member_of_cell.emplace(analysis.cells[c].cell, all.members.size());
      if (added) all.members.emplace_back();
      all.members[it->second].push_back(c);
    }
    groups.push_back(std::move(all));
  } else {
    for (const auto& sequence : sequences) {
      Group group;
      for (std::size_t c = 0; c < analysis.cells.size(); ++c) {
        if (analysis.cells[c].sequence == sequence) group.members.push_back({c});
      }
      groups.push_back(std::move(group));
    }
  }
  const bool race = plan.race != RaceMode::off;
  const BestBy by = plan.race == RaceMode::pooled ? BestBy::geometric_mean : BestBy::median;
  analysis.race_finished = true;
  for (const Group& group : groups) {
    const GroupOutcome outcome =
        run_group(group, analysis.cells, results, race, alpha, by, analysis.pending, analysis.race_finished);
    // A race's cells over the draws the race gave them (all of them, for a race still in its first
    // round); so a race replayed over a full grid's runs reports what the race alone would have.
    for (const auto& members : group.members) {
      for (const std::size_t c : members) {
        CellSummary& cell = analysis.cells[c];
        const std::size_t draws = !race || !outcome.last ? plan.draws
                                  : cell.eliminated_after ? *cell.eliminated_after
                                  : outcome.done ? outcome.draws_tested
                                                           : plan.draws;
        summarize(cell, results, intervals, draws);
        if (race) analysis.runs_used += cell.draws;
      }
    }
    if (!outcome.last) {  // a race before its first test: every cell still in, the lowest median first
      for (const auto& members : group.members) {
        for (const std::size_t c : members) analysis.cells[c].in_best_set = true;
      }
      continue;
    }
    for (std::size_t i = 0; i < outcome.tested.size(); ++i) {
      for (const std::size_t c : group.members[outcome.tested[i]]) {
        analysis.cells[c].in_best_set = outcome.last->in_set[i];
        analysis.cells[c].best = i == outcome.last->best;
      }
    }
  }
  std::sort(analysis.pending.begin(), analysis.pending.end());
  analysis.pending.erase(std::unique(analysis.pending.begin(), analysis.pending.end()), analysis.pending.end());
  for (const auto& sequence : sequences) {
    std::optional<std::size_t> best;
    for (std::size_t c = 0; c < analysis.cells.size(); ++c) {
      const CellSummary& cell = analysis.cells[c];
      if (cell.sequence != sequence || cell.draws == 0) continue;
      // The tested best; before any test (a race's first round), the lowest median so far.
      if (cell.best) {
        best = c;
        break;
      }
      if (!best || cell.metric_median < analysis.cells[*best].metric_median) best = c;
    }
    if (best && std::isfinite(analysis.cells[*best].metric_median)) {
      analysis.cells[*best].best = true;
      analysis.best.push_back(*best);
    }
  }
  return analysis;
}

TextTable cells_table(const Results& results, const SweepAnalysis& analysis) {
  TextTable table;
  table.header.push_back("sequence");
  for (const auto& key : results.plan.swept_keys) table.header.push_back(key);
  for (const char* column : {"draws", "metric_median", "metric_ci_low", "metric_ci_high", "yaw_median", "yaw_ci_low",
                             "yaw_ci_high", "in_best_set", "best", "eliminated_after"}) {
    table.header.push_back(column);
  }
  for (const CellSummary& cell : analysis.cells) {
    std::vector<std::string> row{cell.sequence};
    for (const auto& [key, value] : cell.swept) row.push_back(value);
    row.push_back(std::to_string(cell.draws));
    for (const double v : {cell.metric_median, cell.metric_ci.low, cell.metric_ci.high, cell.yaw_median, cell.yaw_ci.low,
                           cell.yaw_ci.high}) {
      row.push_back(number(v));
    }
    row.push_back(cell.in_best_set ? "true" : "false");
    row.push_back(cell.best ? "true" : "false");
    row.push_back(cell.eliminated_after ? std::to_string(*cell.eliminated_after) : "");
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace es::sweep
