#include "es/core/text_file.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "es/core/error.hpp"

namespace es {

TextFile::TextFile(std::string path) : path_(std::move(path)) {
  std::ifstream in(path_, std::ios::binary);
  if (!in) throw InputError(path_, "cannot open file (missing or unreadable)");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  content_ = buffer.str();
}

bool TextFile::empty_of_data() const {
  TextFile copy = *this;
  copy.pos_ = 0;
  copy.line_ = 0;
  std::string_view line;
  std::size_t n = 0;
  return !copy.next(line, n);
}

bool TextFile::next(std::string_view& line, std::size_t& line_number) {
  while (pos_ < content_.size()) {
    std::size_t end = content_.find('\n', pos_);
    if (end == std::string::npos) end = content_.size();
    std::string_view candidate(content_.data() + pos_, end - pos_);
    pos_ = end + 1;
    ++line_;
    std::size_t first = candidate.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || candidate[first] == '#') continue;
    line = candidate;
    line_number = line_;
    return true;
  }
  return false;
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  auto is_sep = [](char c) { return c == ' ' || c == '\t' || c == ',' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && is_sep(line[i])) ++i;
    std::size_t start = i;
    while (i < line.size() && !is_sep(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

bool parse_double(std::string_view text, double& out) {
  if (text.empty()) return false;
  const char* begin = text.data();
  if (*begin == '+') ++begin;  // from_chars rejects a leading '+', text files may carry one
  auto [ptr, ec] = std::from_chars(begin, text.data() + text.size(), out);
  return ec == std::errc() && ptr == text.data() + text.size() && std::isfinite(out);
}

bool parse_int64(std::string_view text, std::int64_t& out) {
  if (text.empty()) return false;
  const char* begin = text.data();
  if (*begin == '+') ++begin;
  auto [ptr, ec] = std::from_chars(begin, text.data() + text.size(), out);
  return ec == std::errc() && ptr == text.data() + text.size();
}

FieldLine::FieldLine(const std::string& file, std::size_t line_number, std::string_view line,
                     std::size_t expected_fields, std::string_view format)
    : file_(file), line_number_(line_number), line_(line), fields_(split_fields(line)) {
  if (fields_.size() != expected_fields) {
    fail_line(std::to_string(expected_fields) + " fields " + std::string(format) + " but found " +
              std::to_string(fields_.size()));
  }
}

void FieldLine::fail(std::size_t i, std::string_view expected) const {
  throw InputError(file_, line_number_, std::string(fields_[i]),
                   std::string(expected) + " (field " + std::to_string(i + 1) + " of line \"" + std::string(line_) +
                       "\")");
}

void FieldLine::fail_line(std::string_view expected) const {
  std::string_view text = line_;
  while (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  throw InputError(file_, line_number_, std::string(text), std::string(expected));
}

double FieldLine::number(std::size_t i, std::string_view name) const {
  double value = 0;
  if (!parse_double(fields_[i], value)) fail(i, "a number for '" + std::string(name) + "'");
  return value;
}

std::int64_t FieldLine::integer(std::size_t i, std::string_view name) const {
  std::int64_t value = 0;
  if (!parse_int64(fields_[i], value)) fail(i, "an integer for '" + std::string(name) + "'");
  return value;
}

Nanoseconds FieldLine::seconds(std::size_t i, std::string_view name) const {
  Nanoseconds value = 0;
  if (!parse_seconds(fields_[i], value)) fail(i, "a decimal time in seconds for '" + std::string(name) + "'");
  return value;
}

}  // namespace es
