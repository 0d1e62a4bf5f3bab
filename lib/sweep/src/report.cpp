#include "es/sweep/report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>

#include "es/core/atomic_file.hpp"
#include "es/core/python.hpp"
#include "es/sweep/cells.hpp"
#include "es/sweep/sha256.hpp"

namespace es::sweep {
namespace {

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

/// A relative link: each path segment percent-encoded where it is not a URL-safe character.
std::string href(const std::string& relative) {
  std::string out;
  for (unsigned char c : relative) {
    if (std::isalnum(c) || c == '/' || c == '.' || c == '-' || c == '_' || c == '~') {
      out += static_cast<char>(c);
    } else {
      char code[4];
      std::snprintf(code, sizeof code, "%%%02X", c);
      out += code;
    }
  }
  return escape(out);
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string html_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  std::string out = "<div class=\"wide\"><table>\n<tr>";
  for (const auto& h : header) out += "<th>" + escape(h) + "</th>";
  out += "</tr>\n";
  for (const auto& row : rows) {
    out += "<tr>";
    for (const auto& cell : row) out += "<td>" + cell + "</td>";  // cells are HTML already
    out += "</tr>\n";
  }
  return out + "</table></div>\n";
}

std::vector<std::vector<std::string>> escaped(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::vector<std::string>> out;
  for (const auto& row : rows) {
    out.emplace_back();
    for (const auto& cell : row) out.back().push_back(escape(cell));
  }
  return out;
}

/// Table 1 (eval::table1_csv: no cell holds a comma) for the sequences the sweep scored, the
/// better of ours and the paper's proposed value in bold.
std::string table1_html(const Results& results, const io::Catalog& catalog) {
  const std::vector<eval::SequenceScore> scores = best_scores(results, best_runs(results, results.plan.metric));
  std::istringstream csv(eval::table1_csv(scores, catalog));
  std::string line;
  std::getline(csv, line);  // the header; ours are readable names below
  std::vector<std::vector<std::string>> rows;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::stringstream fields(line);
    std::string cell;
    while (std::getline(fields, cell, ',')) cells.push_back(cell);
    cells.resize(9);
    if (cells[1].empty()) continue;  // not in this sweep
    const auto bold = [](const std::string& value, bool strong) { return strong ? "<b>" + value + "</b>" : value; };
    rows.push_back({escape(cells[0]), bold(cells[1], cells[4] == "ours"), bold(cells[2], cells[4] == "paper"),
                    escape(cells[3]), bold(cells[5], cells[8] == "ours"), bold(cells[6], cells[8] == "paper"),
                    escape(cells[7])});
  }
  if (rows.empty()) return "<p>No sequence finished, so there is no Table 1.</p>\n";
  return html_table({"sequence", "position % (ours)", "position % (paper, proposed)", "position % (state of the art)",
                     "yaw deg/m (ours)", "yaw deg/m (paper, proposed)", "yaw deg/m (state of the art)"},
                    rows);
}

/// One cell's draws as points on a log axis shared by its sequence's cells (lo..hi), its median
/// as a bar: static SVG, no script.
std::string draws_strip(const CellSummary& cell, double lo, double hi) {
  constexpr double width = 240;
  const auto x = [&](double v) {
    const double span = std::log(hi) - std::log(lo);
    return 6 + (width - 12) * (span > 0 ? (std::log(v) - std::log(lo)) / span : 0.5);
  };
  std::string svg = "<svg width=\"240\" height=\"18\" role=\"img\" aria-label=\"draws of " + escape(cell_label(cell)) +
                    "\"><line x1=\"6\" y1=\"9\" x2=\"234\" y2=\"9\" stroke=\"#ccc\"/>";
  for (const double v : cell.metric_values) {
    svg += "<circle cx=\"" + format_number("%.1f", x(v)) + "\" cy=\"9\" r=\"3\" fill=\"#37c\" fill-opacity=\"0.6\"/>";
  }
  if (std::isfinite(cell.metric_median) && cell.metric_median > 0) {
    const std::string mx = format_number("%.1f", x(cell.metric_median));
    svg += "<line x1=\"" + mx + "\" y1=\"2\" x2=\"" + mx + "\" y2=\"16\" stroke=\"#c30\" stroke-width=\"2\"/>";
  }
  return svg + "</svg>";
}

/// Every cell over its draws: median and interval, the draws as points beside the median, and
/// whether it is in its sequence's best set (bold: the best; eliminated: when a race dropped it).
std::string cells_html(const Results& results) {
  const SweepAnalysis analysis = analyze(results);
  std::map<std::string, std::pair<double, double>> range;  // per sequence: the draws' lowest and highest
  for (const CellSummary& cell : analysis.cells) {
    for (const double v : cell.metric_values) {
      if (!(v > 0)) continue;
      auto [it, added] = range.emplace(cell.sequence, std::make_pair(v, v));
      it->second.first = std::min(it->second.first, v);
      it->second.second = std::max(it->second.second, v);
    }
  }
  std::vector<std::vector<std::string>> rows;
  for (const CellSummary& cell : analysis.cells) {
    const auto r = range.count(cell.sequence) ? range.at(cell.sequence) : std::make_pair(1.0, 1.0);
    const std::string median = std::isfinite(cell.metric_median) ? format_number("%.4f", cell.metric_median) : "-";
    const std::string label = escape(cell_label(cell));
    rows.push_back({escape(cell.sequence), cell.best ? "<b>" + label + "</b>" : label, std::to_string(cell.draws),
                    median + (std::isfinite(cell.metric_ci.high)
                                  ? " [" + format_number("%.4f", cell.metric_ci.low) + ", " + format_number("%.4f", cell.metric_ci.high) + "]"
                                  : ""),
                    draws_strip(cell, r.first, r.second),
                    cell.in_best_set ? "yes" : (cell.eliminated_after ? "no (dropped after " + std::to_string(*cell.eliminated_after) + " draws)" : "no")});
  }
  return html_table({"sequence", "cell", "draws", "median [95 % interval]", "draws (points) and median (bar), log scale",
                     "in the best set"},
                    rows);
}

std::string metric(const RunRecord& record, const std::string& name, const char* format) {
  const auto it = record.metrics.find(name);
  return it == record.metrics.end() ? "" : format_number(format, it->second);
}

std::string swept_text(const RunSpec& run) {
  std::string text;
  for (const auto& [key, value] : run.swept) text += (text.empty() ? "" : ", ") + key + " = " + value;
  return text.empty() ? "(base settings)" : text;
}

std::string page_date(const ReportOptions& options) {
  if (!options.date.empty()) return options.date;
  std::time_t now = std::time(nullptr);
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH")) now = static_cast<std::time_t>(std::atoll(epoch));
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &utc);
  return text;
}

constexpr const char* kStyle = R"(body{font-family:sans-serif;margin:1.5em;max-width:80em;color:#222}
div.wide{overflow-x:auto}table{border-collapse:collapse;margin:.5em 0 1.5em}th,td{border:1px solid #ccc;padding:.25em .5em;font-size:90%;vertical-align:middle}
th{background:#eee}td.failed{color:#b00}img.thumb{width:144px;height:144px}figure{display:inline-block;margin:.5em}
pre{background:#f6f6f6;padding:.5em;overflow:auto}dt{font-weight:bold}dd{margin:0 0 .5em 1em})";

}  // namespace

std::string report_html(const std::filesystem::path& sweep_dir, const Results& results, const io::Catalog& catalog,
                        const ReportOptions& options) {
  const Plan& plan = results.plan;
  const std::string title = "es-sweep: " + std::filesystem::absolute(sweep_dir).lexically_normal().filename().string();
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << escape(title)
      << "</title>\n<style>\n" << kStyle << "\n</style>\n</head>\n<body>\n<h1>" << escape(title) << "</h1>\n";
  out << "<p>" << results.records.size() << " runs, " << results.failed() << " failed, " << results.missing()
      << " not finished. Best run per sequence by <code>" << escape(plan.metric)
      << "</code> (lower is better). Data: <a href=\"results.csv\">results.csv</a>, <a href=\"best_table1.md\">"
         "best_table1.md</a>, <a href=\"best_table2.md\">best_table2.md</a>, <a href=\"manifest.json\">manifest.json</a>."
         "</p>\n";

  out << "<h2>Table 1: mean position error (% of trajectory length) and mean yaw error (deg/m), beside the paper</h2>\n"
      << table1_html(results, catalog);
  const TextTable table2 = settings_table(results, best_runs(results, plan.metric));
  out << "<h2>Table 2: the settings of the best runs</h2>\n" << html_table(table2.header, escaped(table2.rows));

  std::vector<std::string> sequences;
  for (const auto& run : plan.runs) {
    if (std::find(sequences.begin(), sequences.end(), run.sequence.name) == sequences.end()) {
      sequences.push_back(run.sequence.name);
    }
  }
  if (plan.draws > 1) {
    out << "<h2>Cells over draws</h2>\n<p>Each cell's " << plan.draws << " draws (the frame clock moved within one frame "
        << "period; <a href=\"cells.csv\">cells.csv</a>). The best set holds the cells a paired test on the common draws "
        << "cannot tell from the best at 5 % (Holm-corrected).</p>\n" << cells_html(results);
  }
  out << "<h2>Heatmaps</h2>\n";
  bool any_heatmap = false;
  for (const auto& sequence : sequences) {
    const std::string file = "heatmaps/" + sequence + ".png";
    if (!std::filesystem::exists(sweep_dir / file)) continue;
    any_heatmap = true;
    out << "<figure><a href=\"" << href(file) << "\"><img src=\"" << href(file) << "\" alt=\"heatmap of "
        << escape(sequence) << "\"></a><figcaption>" << escape(sequence) << "</figcaption></figure>\n";
  }
  if (!any_heatmap) {
    out << "<p>No heatmap: " << (plan.heatmap.size() == 2 ? "not drawn (python3-matplotlib)" : "the grid names no heatmap axes")
        << ".</p>\n";
  }

  out << "<h2>Runs</h2>\n";
  std::vector<std::vector<std::string>> rows;
  std::vector<std::vector<std::string>> failures;
  for (std::size_t i = 0; i < results.records.size(); ++i) {
    const RunSpec& run = plan.runs[i];
    const RunRecord& record = results.records[i];
    const std::string dir = "runs/" + run.id + "/";
    std::string figure;
    if (std::filesystem::exists(sweep_dir / dir / "thumb.png") && std::filesystem::exists(sweep_dir / dir / "figure.png")) {
      figure = "<a href=\"" + href(dir + "figure.png") + "\"><img class=\"thumb\" src=\"" + href(dir + "thumb.png") +
               "\" alt=\"trajectory of " + escape(run.id) + "\"></a>";
    } else if (std::filesystem::exists(sweep_dir / dir / "plot.json")) {
      figure = "not drawn (python3-matplotlib)";
    }
    std::string files;
    for (const char* name : {"log.txt", "eval.json", "trajectory.txt", "settings.yaml"}) {
      if (std::filesystem::exists(sweep_dir / dir / name)) {
        files += std::string(files.empty() ? "" : " ") + "<a href=\"" + href(dir + name) + "\">" + name + "</a>";
      }
    }
    if (record.status == "eliminated" || record.status == "skipped") continue;  // a race never needed them
    rows.push_back({escape(run.sequence.name), escape(swept_text(run)) + (plan.draws > 1 ? ", draw " + std::to_string(run.draw) : ""),
                    record.status == "ok" ? "ok" : "<span class=\"failed\">" + escape(record.status) + "</span>",
                    metric(record, kPositionMetric, "%.4f"), metric(record, kYawMetric, "%.4f"),
                    metric(record, "reinitializations", "%.0f"), figure, files});
    if (record.status != "ok") {
      failures.push_back({escape(run.sequence.name), escape(swept_text(run)), escape(record.status),
                          escape(record.reason), files});
    }
  }
  out << html_table({"sequence", "settings", "status", "position %", "yaw deg/m", "restarts", "trajectory", "files"},
                    rows);

  out << "<h2>Failures</h2>\n";
  if (failures.empty()) {
    out << "<p>None: every run finished with a score.</p>\n";
  } else {
    out << html_table({"sequence", "settings", "status", "reason", "files"}, failures);
  }

  out << "<h2>Provenance</h2>\n<dl>\n<dt>grid</dt><dd>";
  if (!options.grid_file.empty()) out << "<code>" << escape(options.grid_file.string()) << "</code>";
  out << " (" << plan.runs.size() << " runs over " << sequences.size() << " sequences; swept: ";
  for (std::size_t k = 0; k < plan.swept_keys.size(); ++k) out << (k ? ", " : "") << "<code>" << escape(plan.swept_keys[k]) << "</code>";
  if (plan.swept_keys.empty()) out << "nothing";
  out << "; runner " << escape(plan.runner) << ")";
  if (!options.grid_file.empty() && std::filesystem::exists(options.grid_file)) {
    out << "<pre>" << escape(read_text(options.grid_file)) << "</pre>";
  }
  out << "</dd>\n<dt>catalog</dt><dd><code>" << escape(catalog.file().string()) << "</code>, SHA-256 "
      << sha256_hex(read_text(catalog.file())) << "</dd>\n";
  out << "<dt>code</dt><dd>runs keyed with es " << escape(plan.version) << "; page written by es "
      << escape(es_version()) << "</dd>\n";
  out << "<dt>date</dt><dd>" << escape(page_date(options)) << "</dd>\n</dl>\n</body>\n</html>\n";
  return out.str();
}

std::filesystem::path write_report(const std::filesystem::path& sweep_dir, const Results& results,
                                   const io::Catalog& catalog, const ReportOptions& options) {
  if (options.draw) {
    std::vector<std::string> args{"--runs"};
    for (std::size_t i = 0; i < results.records.size(); ++i) {
      const std::filesystem::path dir = run_dir(sweep_dir, results.plan.runs[i]);
      if (results.records[i].status == "ok" && std::filesystem::exists(dir / "plot.json") &&
          (!std::filesystem::exists(dir / "figure.png") || !std::filesystem::exists(dir / "thumb.png"))) {
        args.push_back(dir.string());
      }
    }
    if (args.size() > 1) {
      const std::string unavailable = python_script_unavailable("plot_trajectory.py");
      if (!unavailable.empty()) {
        std::cerr << "es-sweep: run figures not drawn: " << unavailable << "\n";
      } else if (const int status = run_python_script("plot_trajectory.py", args); status != 0) {
        std::cerr << "es-sweep: run figures not drawn (python/plot_trajectory.py exit " << status << ")\n";
      }
    }
  }
  const std::filesystem::path page = sweep_dir / "report.html";
  write_file_atomic(page, report_html(sweep_dir, results, catalog, options));
  return page;
}

}  // namespace es::sweep
