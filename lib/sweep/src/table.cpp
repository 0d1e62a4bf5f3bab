#include "es/sweep/table.hpp"

#include <algorithm>
#include <cstdio>

namespace es::sweep {
namespace {

std::string csv_cell(const std::string& cell) {
  if (cell.find_first_of(",\"\n\r") == std::string::npos) return cell;
  std::string quoted = "\"";
  for (const char c : cell) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string markdown_cell(std::string cell) {
  std::replace(cell.begin(), cell.end(), '\n', ' ');
  std::string escaped;
  for (const char c : cell) escaped += (c == '|') ? std::string("\\|") : std::string(1, c);
  return escaped;
}

}  // namespace

std::string TextTable::markdown() const {
  std::vector<std::size_t> width(header.size(), 3);
  auto measure = [&](const std::vector<std::string>& row) {
    for (std::size_t i = 0; i < row.size() && i < width.size(); ++i) width[i] = std::max(width[i], markdown_cell(row[i]).size());
  };
  measure(header);
  for (const auto& row : rows) measure(row);
  auto line = [&](const std::vector<std::string>& row) {
    std::string text = "|";
    for (std::size_t i = 0; i < width.size(); ++i) {
      const std::string cell = i < row.size() ? markdown_cell(row[i]) : "";
      text += " " + cell + std::string(width[i] - cell.size(), ' ') + " |";
    }
    return text + "\n";
  };
  std::string text = line(header) + "|";
  for (const std::size_t w : width) text += std::string(w + 2, '-') + "|";
  text += "\n";
  for (const auto& row : rows) text += line(row);
  return text;
}

std::string TextTable::csv() const {
  auto line = [](const std::vector<std::string>& row) {
    std::string text;
    for (std::size_t i = 0; i < row.size(); ++i) text += (i ? "," : "") + csv_cell(row[i]);
    return text + "\n";
  };
  std::string text = line(header);
  for (const auto& row : rows) text += line(row);
  return text;
}

std::string format_number(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

}  // namespace es::sweep
