#pragma once
// Time inside es is int64 nanoseconds. Text files carry seconds with up to 12 decimals; they are
// parsed exactly as decimals (never through a double), so 1468941032.275531768799 keeps every ns.
#include <cstdint>
#include <string>
#include <string_view>

namespace es {

using Nanoseconds = std::int64_t;
constexpr Nanoseconds kNanosecondsPerSecond = 1'000'000'000;

/// Seconds as a double; exact to well below a microsecond for relative times.
inline double to_seconds(Nanoseconds t) { return static_cast<double>(t) * 1e-9; }

/// Nearest nanosecond to a time in seconds.
Nanoseconds from_seconds(double seconds);

/// Parses a decimal number of seconds ("12", "12.5", "1468941032.275531768799", "-0.25") into
/// nanoseconds, rounding half away from zero at the tenth decimal. Returns false for anything
/// that is not a plain decimal (exponents, signs in the middle, empty text, overflow).
bool parse_seconds(std::string_view text, Nanoseconds& out);

/// Nanoseconds as seconds with 9 decimals, exact ("1468941032.275531769").
std::string format_seconds(Nanoseconds t);

}  // namespace es
