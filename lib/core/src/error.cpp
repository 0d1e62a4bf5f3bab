#include "es/core/error.hpp"

namespace es {
namespace {

std::string shorten(const std::string& text) {
  constexpr std::size_t kMax = 120;
  return text.size() <= kMax ? text : text.substr(0, kMax) + "...";
}

}  // namespace

InputError::InputError(std::string file, std::size_t line, std::string text, std::string expected)
    : std::runtime_error(file + ":" + std::to_string(line) + ": expected " + expected + ", got \"" + shorten(text) +
                         "\""),
      file_(std::move(file)),
      line_(line),
      text_(std::move(text)),
      expected_(std::move(expected)) {}

InputError::InputError(std::string file, std::string message)
    : std::runtime_error(file + ": " + message), file_(std::move(file)), expected_(std::move(message)) {}

}  // namespace es
