#pragma once
// Strict reading of small whitespace-separated text tables (imu.txt, groundtruth.txt, TUM files,
// calib.txt, images.txt). Every malformed field becomes an InputError naming file and line.
// events.txt has its own fast parser in lib/io; this one favours clarity over speed.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "es/core/time.hpp"

namespace es {

class TextFile {
 public:
  /// Reads the whole file; throws InputError if it is missing or unreadable.
  explicit TextFile(std::string path);
  /// A table already in memory (an archive entry); `name` stands for the file in errors.
  TextFile(std::string name, std::string content) : path_(std::move(name)), content_(std::move(content)) {}

  const std::string& path() const { return path_; }
  bool empty_of_data() const;  ///< true if the file holds no data line

  /// Advances to the next data line: blank lines and lines starting with '#' are skipped.
  /// Returns false at the end of the file. `line_number` is 1-based.
  bool next(std::string_view& line, std::size_t& line_number);

 private:
  std::string path_;
  std::string content_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;
};

/// Splits `line` on spaces, tabs, commas and a trailing '\r'.
std::vector<std::string_view> split_fields(std::string_view line);

/// A data line split into fields, with strict typed accessors that throw InputError.
/// `format` describes the whole line, e.g. "'t ax ay az gx gy gz'".
class FieldLine {
 public:
  FieldLine(const std::string& file, std::size_t line_number, std::string_view line, std::size_t expected_fields,
            std::string_view format);
  /// The file name is kept by reference: a temporary would dangle (an ASan use-after-free in
  /// read_scores_csv, which passed path.string()).
  FieldLine(std::string&& file, std::size_t line_number, std::string_view line, std::size_t expected_fields,
            std::string_view format) = delete;

  std::size_t size() const { return fields_.size(); }
  std::string_view field(std::size_t i) const { return fields_[i]; }
  double number(std::size_t i, std::string_view name) const;
  std::int64_t integer(std::size_t i, std::string_view name) const;
  Nanoseconds seconds(std::size_t i, std::string_view name) const;
  [[noreturn]] void fail(std::size_t i, std::string_view expected) const;
  [[noreturn]] void fail_line(std::string_view expected) const;

 private:
  const std::string& file_;
  std::size_t line_number_;
  std::string_view line_;
  std::vector<std::string_view> fields_;
};

/// Strict full-string number parsing (no leading/trailing junk). Return false on any error.
bool parse_double(std::string_view text, double& out);
bool parse_int64(std::string_view text, std::int64_t& out);

}  // namespace es
