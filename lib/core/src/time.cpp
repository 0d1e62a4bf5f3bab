#include "es/core/time.hpp"

#include <cmath>
#include <limits>

namespace es {

Nanoseconds from_seconds(double seconds) { return static_cast<Nanoseconds>(std::llround(seconds * 1e9)); }

bool parse_seconds(std::string_view text, Nanoseconds& out) {
  std::size_t i = 0;
  bool negative = false;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) {
    negative = text[i] == '-';
    ++i;
  }
  constexpr std::int64_t kMaxWholeSeconds = std::numeric_limits<std::int64_t>::max() / kNanosecondsPerSecond - 1;
  std::int64_t whole = 0;
  std::size_t whole_digits = 0;
  for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i, ++whole_digits) {
    whole = whole * 10 + (text[i] - '0');
    if (whole > kMaxWholeSeconds) return false;
  }
  std::int64_t fraction = 0;  // in nanoseconds
  std::size_t fraction_digits = 0;
  bool round_up = false;
  if (i < text.size() && text[i] == '.') {
    ++i;
    for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i, ++fraction_digits) {
      if (fraction_digits < 9) {
        fraction = fraction * 10 + (text[i] - '0');
      } else if (fraction_digits == 9) {
        round_up = text[i] >= '5';
      }
    }
  }
  if (i != text.size() || whole_digits + fraction_digits == 0) return false;
  for (std::size_t d = fraction_digits; d < 9; ++d) fraction *= 10;
  Nanoseconds value = whole * kNanosecondsPerSecond + fraction + (round_up ? 1 : 0);
  out = negative ? -value : value;
  return true;
}

std::string format_seconds(Nanoseconds t) {
  const bool negative = t < 0;
  // Work in unsigned so that the most negative value does not overflow.
  const auto magnitude = negative ? static_cast<std::uint64_t>(-(t + 1)) + 1 : static_cast<std::uint64_t>(t);
  std::string fraction = std::to_string(magnitude % kNanosecondsPerSecond);
  fraction.insert(0, 9 - fraction.size(), '0');
  return (negative ? "-" : "") + std::to_string(magnitude / kNanosecondsPerSecond) + "." + fraction;
}

}  // namespace es
