#pragma once
// A small text table rendered as Markdown (for people) or CSV (for programs), so every table a
// sweep writes has both forms from one set of cells.
#include <string>
#include <vector>

namespace es::sweep {

struct TextTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  std::string markdown() const;
  /// RFC 4180: cells with commas, quotes or newlines are quoted, quotes doubled.
  std::string csv() const;
};

/// printf-style formatting of one number ("%.6g", "%.3f").
std::string format_number(const char* format, double value);

}  // namespace es::sweep
