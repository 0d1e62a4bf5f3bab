#pragma once
// Bad input is reported, never skipped: an InputError names the file, the line, the offending text
// and what was expected, and every tool turns it into exit code 2 (see tool.hpp).
#include <cstddef>
#include <stdexcept>
#include <string>

namespace es {

constexpr int kExitInputError = 2;

class InputError : public std::runtime_error {
 public:
  /// An error at one line of a file: "FILE:LINE: expected EXPECTED, got "TEXT"".
  InputError(std::string file, std::size_t line, std::string text, std::string expected);
  /// An error about a whole file (missing, empty, unreadable) or a setting: "FILE: MESSAGE".
  InputError(std::string file, std::string message);

  const std::string& file() const { return file_; }
  /// 1-based line number, 0 when the error concerns the whole file.
  std::size_t line() const { return line_; }
  const std::string& text() const { return text_; }
  const std::string& expected() const { return expected_; }

 private:
  std::string file_;
  std::size_t line_ = 0;
  std::string text_;
  std::string expected_;
};

}  // namespace es
