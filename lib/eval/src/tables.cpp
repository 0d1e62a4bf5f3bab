#include "es/eval/tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "es/core/error.hpp"
#include "es/core/text_file.hpp"

namespace es::eval {

namespace {

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

/// Rounds to the paper's two decimals as an integer count of hundredths, so comparisons are exact.
long long hundredths(double value) { return std::llround(value * 100.0); }

std::map<std::string, SequenceScore> index_scores(const std::vector<SequenceScore>& scores,
                                                  const io::Catalog& catalog) {
  std::map<std::string, SequenceScore> by_name;
  for (const SequenceScore& s : scores) {
    if (catalog.find(s.sequence) == nullptr) {
      throw std::invalid_argument("Table 1: sequence '" + s.sequence + "' is not in " + catalog.file().string());
    }
    by_name[s.sequence] = s;
  }
  return by_name;
}

const char* better_name(Better b) {
  switch (b) {
    case Better::Ours: return "ours";
    case Better::Paper: return "paper";
    case Better::Tie: return "tie";
  }
  return "";
}

/// Markdown cells "ours | proposed" with the better bold (both on a tie); ours with its range over
/// draws after it when it has one (the mark compares the median).
std::string markdown_pair(double ours, const std::optional<ScoreRange>& range, double paper) {
  const Better b = compare_to_paper(ours, paper);
  const auto cell = [](double v, bool bold) { return bold ? "**" + fixed(v, 2) + "**" : fixed(v, 2); };
  const std::string spread = range ? " [" + fixed(range->low, 2) + "\u2013" + fixed(range->high, 2) + "]" : "";
  return cell(ours, b != Better::Paper) + spread + " | " + cell(paper, b != Better::Ours);
}

bool has_ranges(const std::vector<SequenceScore>& scores) {
  return std::any_of(scores.begin(), scores.end(), [](const SequenceScore& s) { return s.position_range.has_value(); });
}

std::string range_cells(const std::optional<ScoreRange>& range) {
  return range ? fixed(range->low, 4) + "," + fixed(range->high, 4) : ",";
}

/// The accumulator settings of Table 2 in column order, as written in the YAML.
const std::vector<std::pair<std::string, std::string>>& table2_columns() {
  static const std::vector<std::pair<std::string, std::string>> columns = {
      {"slice_method", "Slice method"},           {"frame_rate_hz", "Frame rate (Hz)"},
      {"no_motion_threshold", "No-motion threshold"}, {"polarity", "Polarity"},
      {"decay_function", "Decay function"},       {"event_contribution", "Event contribution"},
      {"event_window_size", "Event window size"}};
  return columns;
}

std::string setting(const YAML::Node& accumulator, const std::string& key) {
  const YAML::Node node = accumulator[key];
  if (!node || !node.IsScalar()) return "";
  return node.Scalar();
}

/// (name, accumulator node) for every sequence, then for every other_settings entry.
std::vector<std::pair<std::string, YAML::Node>> table2_rows(const io::Catalog& catalog) {
  std::vector<std::pair<std::string, YAML::Node>> rows;
  for (const io::SequenceEntry& s : catalog.sequences()) rows.emplace_back(s.name, s.accumulator);
  const YAML::Node other = catalog.root()["other_settings"];
  if (other && other.IsMap()) {
    for (const auto& entry : other) rows.emplace_back(entry.first.Scalar(), entry.second["accumulator"]);
  }
  return rows;
}

}  // namespace

Better compare_to_paper(double ours, double paper) {
  const long long a = hundredths(ours), b = hundredths(paper);
  if (a < b) return Better::Ours;
  if (b < a) return Better::Paper;
  return Better::Tie;
}

std::vector<SequenceScore> read_scores_csv(const std::filesystem::path& path, const io::Catalog& catalog) {
  const std::string file_name = path.string();  // outlives every FieldLine, which keeps a reference
  TextFile file(file_name);
  std::string_view line;
  std::size_t line_number = 0;
  if (!file.next(line, line_number)) {
    throw InputError(path.string(), "empty; expected a header with sequence,mean_position_error_pct,"
                                    "mean_yaw_error_deg_per_m");
  }
  const std::vector<std::string_view> header = split_fields(line);
  const auto column = [&](std::string_view name) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    throw InputError(path.string(), line_number, std::string(line),
                     "a header with a '" + std::string(name) + "' column");
  };
  const std::size_t sequence_col = column("sequence");
  const std::size_t position_col = column("mean_position_error_pct");
  const std::size_t yaw_col = column("mean_yaw_error_deg_per_m");

  std::vector<SequenceScore> scores;
  std::set<std::string> seen;
  while (file.next(line, line_number)) {
    const FieldLine fields(file_name, line_number, line, header.size(), "the header's columns");
    SequenceScore s;
    s.sequence = std::string(fields.field(sequence_col));
    if (catalog.find(s.sequence) == nullptr) fields.fail(sequence_col, "a sequence of " + catalog.file().string());
    if (!seen.insert(s.sequence).second) fields.fail(sequence_col, "one row per sequence (this one repeats)");
    s.position_pct = fields.number(position_col, "mean_position_error_pct");
    s.yaw_deg_per_m = fields.number(yaw_col, "mean_yaw_error_deg_per_m");
    scores.push_back(s);
  }
  return scores;
}

std::string table1_markdown(const std::vector<SequenceScore>& scores, const io::Catalog& catalog) {
  const auto by_name = index_scores(scores, catalog);
  std::ostringstream out;
  out << "| Sequence | Position error (%) ours | proposed (paper) | state of the art (paper) "
         "| Yaw error (deg/m) ours | proposed (paper) | state of the art (paper) |\n"
      << "|---|---:|---:|---:|---:|---:|---:|\n";
  for (const io::SequenceEntry& s : catalog.sequences()) {
    const auto it = by_name.find(s.name);
    out << "| " << s.name << " | ";
    if (it == by_name.end()) {
      out << "- | " << fixed(s.proposed.position_pct, 2) << " | " << fixed(s.state_of_the_art.position_pct, 2)
          << " | - | " << fixed(s.proposed.yaw_deg_per_m, 2) << " | " << fixed(s.state_of_the_art.yaw_deg_per_m, 2);
    } else {
      out << markdown_pair(it->second.position_pct, it->second.position_range, s.proposed.position_pct) << " | "
          << fixed(s.state_of_the_art.position_pct, 2) << " | "
          << markdown_pair(it->second.yaw_deg_per_m, it->second.yaw_range, s.proposed.yaw_deg_per_m) << " | "
          << fixed(s.state_of_the_art.yaw_deg_per_m, 2);
    }
    out << " |\n";
  }
  out << "\nBold: the better of ours and the paper's proposed setting at two decimals (both on a tie).\n";
  if (has_ranges(scores)) out << "Ours over draws: the median [lowest\u2013highest draw]; bold compares medians.\n";
  return out.str();
}

std::string table1_csv(const std::vector<SequenceScore>& scores, const io::Catalog& catalog) {
  const auto by_name = index_scores(scores, catalog);
  std::ostringstream out;
  out << "sequence,position_pct_ours,position_pct_proposed,position_pct_state_of_the_art,better_position,"
         "yaw_deg_per_m_ours,yaw_deg_per_m_proposed,yaw_deg_per_m_state_of_the_art,better_yaw";
  const bool ranges = has_ranges(scores);
  out << (ranges ? ",position_pct_ours_low,position_pct_ours_high,yaw_deg_per_m_ours_low,yaw_deg_per_m_ours_high\n" : "\n");
  for (const io::SequenceEntry& s : catalog.sequences()) {
    const auto it = by_name.find(s.name);
    const bool have = it != by_name.end();
    out << s.name << ',' << (have ? fixed(it->second.position_pct, 4) : "") << ','
        << fixed(s.proposed.position_pct, 2) << ',' << fixed(s.state_of_the_art.position_pct, 2) << ','
        << (have ? better_name(compare_to_paper(it->second.position_pct, s.proposed.position_pct)) : "") << ','
        << (have ? fixed(it->second.yaw_deg_per_m, 4) : "") << ',' << fixed(s.proposed.yaw_deg_per_m, 2) << ','
        << fixed(s.state_of_the_art.yaw_deg_per_m, 2) << ','
        << (have ? better_name(compare_to_paper(it->second.yaw_deg_per_m, s.proposed.yaw_deg_per_m)) : "");
    if (ranges) {
      out << ',' << range_cells(have ? it->second.position_range : std::nullopt) << ','
          << range_cells(have ? it->second.yaw_range : std::nullopt);
    }
    out << '\n';
  }
  return out.str();
}

std::string table2_markdown(const io::Catalog& catalog) {
  std::ostringstream out;
  out << "| Sequence |";
  for (const auto& [key, title] : table2_columns()) out << ' ' << title << " |";
  out << "\n|---|";
  for (std::size_t i = 0; i < table2_columns().size(); ++i) out << "---|";
  out << '\n';
  for (const auto& [name, accumulator] : table2_rows(catalog)) {
    out << "| " << name << " |";
    for (const auto& [key, title] : table2_columns()) {
      const std::string value = setting(accumulator, key);
      out << ' ' << (value.empty() ? "-" : value) << " |";
    }
    out << '\n';
  }
  return out.str();
}

std::string table2_csv(const io::Catalog& catalog) {
  std::ostringstream out;
  out << "sequence";
  for (const auto& [key, title] : table2_columns()) out << ',' << key;
  out << '\n';
  for (const auto& [name, accumulator] : table2_rows(catalog)) {
    out << name;
    for (const auto& [key, title] : table2_columns()) out << ',' << setting(accumulator, key);
    out << '\n';
  }
  return out.str();
}

}  // namespace es::eval
