#include "es/io/events_text.hpp"

#include <algorithm>
#include <cstring>
#include <limits>

#include "es/core/error.hpp"
#include "es/core/text_file.hpp"
#include "events_memory.hpp"

namespace es::io {
namespace {

constexpr std::int64_t kPow10[10] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000};
// Beyond this many whole-second digits the fast path defers to parse_seconds' overflow checks.
constexpr int kMaxFastWholeDigits = 10;
constexpr std::int64_t kMaxWholeSeconds = std::numeric_limits<std::int64_t>::max() / kNanosecondsPerSecond - 1;

inline bool is_digit(char c) { return static_cast<unsigned char>(c - '0') < 10; }

// Eight ASCII digits at p (p[0] most significant) as a number, or -1 if any of them is not a
// digit. Little-endian SWAR: three multiply-shift steps combine 1, 2, then 4 digits at a time.
inline std::int64_t eight_digits(const char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  // Each byte must be in '0'..'9': high nibble 3 (so the subtraction borrows nowhere), low nibble
  // at most 9 (so adding 6 stays below 16).
  if ((v & 0xF0F0F0F0F0F0F0F0ull) != 0x3030303030303030ull) return -1;
  const std::uint64_t digits = v - 0x3030303030303030ull;
  if (((digits + 0x0606060606060606ull) & 0xF0F0F0F0F0F0F0F0ull) != 0) return -1;
  std::uint64_t x = digits;
  x = (x * 10 + (x >> 8)) & 0x00FF00FF00FF00FFull;
  x = (x * 100 + (x >> 16)) & 0x0000FFFF0000FFFFull;
  x = (x * 10000 + (x >> 32)) & 0xFFFFFFFFull;
  return static_cast<std::int64_t>(x);
}

// The whole seconds of the previous fast line, as the bytes "S." and their value: ECD's whole
// seconds change once a second, so most lines compare 16 bytes instead of converting the digits.
struct WholeSeconds {
  std::uint64_t text[2] = {0, 0};
  std::uint64_t mask[2] = {0, 0};  ///< the bytes of the digits and the '.'
  std::int64_t value = 0;
  std::int64_t digits = 0;
  bool valid = false;
};

inline bool same_whole_seconds(const char* p, const char* end, const WholeSeconds& cache) {
  if (!cache.valid || end - p < 16) return false;
  std::uint64_t a, b;
  std::memcpy(&a, p, 8);
  std::memcpy(&b, p + 8, 8);
  return ((a ^ cache.text[0]) & cache.mask[0]) == 0 && ((b ^ cache.text[1]) & cache.mask[1]) == 0;
}

// Remembers the `digits` digits at `p` (followed by '.') as `value`, when 16 bytes are there.
inline void remember_whole_seconds(const char* p, const char* end, std::int64_t digits, std::int64_t value,
                                   WholeSeconds& cache) {
  cache.valid = end - p >= 16;
  if (!cache.valid) return;
  std::memcpy(&cache.text[0], p, 8);
  std::memcpy(&cache.text[1], p + 8, 8);
  const std::int64_t bytes = digits + 1;  // at most 11 (kMaxFastWholeDigits + '.')
  cache.mask[0] = bytes >= 8 ? ~0ull : (1ull << (8 * bytes)) - 1;
  cache.mask[1] = bytes <= 8 ? 0ull : (1ull << (8 * (bytes - 8))) - 1;
  cache.value = value;
  cache.digits = digits;
}

// The common ECD line "S.F X Y P\n" (optionally "\r\n"), with S.F as parse_seconds reads it.
// Returns the position after the newline, or nullptr when the line needs the strict path. Never
// reads past `end`, nor acts on bytes past the line's '\n': every test stops at a character that
// is not the expected one, and the 8- and 16-byte loads are taken only with room before `end`.
inline const char* parse_fast_line(const char* p, const char* end, int width, int height, WholeSeconds& seconds,
                                   Event& out) {
  std::int64_t whole = 0;
  const char* start = p;
  if (same_whole_seconds(p, end, seconds)) {
    whole = seconds.value;
    p += seconds.digits;
  } else {
    // At most one digit more than the fast path takes, so that a long number cannot overflow (UBSan).
    while (is_digit(*p) && p - start <= kMaxFastWholeDigits) whole = whole * 10 + (*p++ - '0');
    const auto whole_digits = p - start;
    if (whole_digits == 0 || whole_digits > kMaxFastWholeDigits || whole > kMaxWholeSeconds || *p != '.') return nullptr;
    remember_whole_seconds(start, end, whole_digits, whole, seconds);
  }
  ++p;
  std::int64_t fraction = 0;
  std::int64_t fraction_digits = 0;
  if (end - p >= 10 && is_digit(p[8]) && !is_digit(p[9])) {
    // Nine decimals, as ECD writes them: the first eight in one go.
    fraction = eight_digits(p);
    if (fraction < 0) return nullptr;
    fraction = fraction * 10 + (p[8] - '0');
    fraction_digits = 9;
    p += 9;
  } else {
    start = p;
    while (is_digit(*p) && p - start <= 9) fraction = fraction * 10 + (*p++ - '0');
    fraction_digits = p - start;
  }
  if (fraction_digits == 0 || fraction_digits > 9 || *p != ' ') return nullptr;
  ++p;
  unsigned x = 0;
  start = p;
  while (is_digit(*p)) x = x * 10 + static_cast<unsigned>(*p++ - '0');
  if (p == start || p - start > 5 || *p != ' ' || x >= static_cast<unsigned>(width)) return nullptr;
  ++p;
  unsigned y = 0;
  start = p;
  while (is_digit(*p)) y = y * 10 + static_cast<unsigned>(*p++ - '0');
  if (p == start || p - start > 5 || *p != ' ' || y >= static_cast<unsigned>(height)) return nullptr;
  ++p;
  const char polarity = *p++;
  if (polarity != '0' && polarity != '1') return nullptr;
  if (*p == '\r') ++p;
  if (*p != '\n') return nullptr;
  out.t = whole * kNanosecondsPerSecond + fraction * kPow10[9 - fraction_digits];
  out.x = static_cast<std::uint16_t>(x);
  out.y = static_cast<std::uint16_t>(y);
  out.polarity = static_cast<std::uint8_t>(polarity - '0');
  return p + 1;
}

// The strict path for one line the fast path declined: accepts every form parse_seconds and
// split_fields accept, skips blank and comment lines (returns false), throws on anything else.
bool parse_strict_line(std::string_view line, const std::string& file, std::size_t line_number, int width,
                       int height, bool last_without_newline, Nanoseconds previous_t, bool has_previous,
                       Event& out) {
  const std::size_t first = line.find_first_not_of(" \t\r");
  if (first == std::string_view::npos || line[first] == '#') return false;
  const auto fields = split_fields(line);
  if (fields.size() != 4 && last_without_newline) {
    std::string_view text = line;
    while (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    throw InputError(file, line_number, std::string(text),
                     "4 fields 't x y p' (the last line has no newline: the file looks truncated)");
  }
  FieldLine f(file, line_number, line, 4, "'t x y p'");
  const Nanoseconds t = f.seconds(0, "t");
  const std::int64_t x = f.integer(1, "x");
  if (x < 0 || x >= width) f.fail(1, "an integer x in [0, " + std::to_string(width) + ") (sensor width)");
  const std::int64_t y = f.integer(2, "y");
  if (y < 0 || y >= height) f.fail(2, "an integer y in [0, " + std::to_string(height) + ") (sensor height)");
  const std::string_view p = f.field(3);
  if (p != "0" && p != "1") f.fail(3, "polarity 0 or 1");
  if (has_previous && t < previous_t) {
    f.fail(0, "a time not before the previous event's " + format_seconds(previous_t) + " (events must be sorted)");
  }
  out = Event{t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(p[0] - '0')};
  return true;
}

// Parses lines in [p, end), where end[-1] == '\n'. Appends to events, advances line_number.
// previous_t: the last event's time so far (numeric_limits::min() before the first).
void parse_block(const char* p, const char* end, const std::string& file, int width, int height,
                 bool last_without_newline, std::size_t& line_number, Nanoseconds& previous_t, Events& events) {
  const std::size_t before = events.size();
  const bool had_previous = previous_t != std::numeric_limits<Nanoseconds>::min();
  WholeSeconds seconds;
  while (p < end) {
    ++line_number;
    // The fast path writes its event in place (taken back if the line is not for it): an event
    // built on the stack field by field and pushed as 16 bytes stalled on a failed store
    // forwarding every time (~1/3 of the parse's time by perf).
    Event& fast = events.emplace_back();
    const char* next = parse_fast_line(p, end, width, height, seconds, fast);
    if (next != nullptr && fast.t >= previous_t) {
      previous_t = fast.t;
      p = next;
      continue;
    }
    events.pop_back();
    const char* newline = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const std::string_view line(p, static_cast<std::size_t>(newline - p));
    Event strict;
    if (parse_strict_line(line, file, line_number, width, height, last_without_newline, previous_t,
                          had_previous || events.size() > before, strict)) {
      events.push_back(strict);
      previous_t = strict.t;
    }
    p = newline + 1;
  }
}

char* write_unsigned(char* out, std::uint64_t value) {
  char digits[20];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + value % 10);
    value /= 10;
  } while (value != 0);
  while (n > 0) *out++ = digits[--n];
  return out;
}

// memchr is vectorized in glibc: several times faster than a plain counting loop.
std::size_t count_lines(std::string_view text) {
  std::size_t lines = 1;
  const char* p = text.data();
  const char* const end = p + text.size();
  while ((p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)))) != nullptr) {
    ++lines;
    ++p;
  }
  return lines;
}

}  // namespace

EventsTextParser::EventsTextParser(std::string file, int width, int height)
    : file_(std::move(file)), width_(width), height_(height), previous_t_(std::numeric_limits<Nanoseconds>::min()) {}

void EventsTextParser::parse(const char* begin, const char* end, bool last_without_newline, Events& out) {
  const std::size_t before = out.size();
  parse_block(begin, end, file_, width_, height_, last_without_newline, line_number_, previous_t_, out);
  count_ += out.size() - before;
}

void EventsTextParser::parse_lines(const char* begin, const char* end, Events& out) { parse(begin, end, false, out); }

void EventsTextParser::parse_last_line(std::string_view line, Events& out) {
  // Give the line its newline in a copy so that the block parser applies unchanged.
  std::string copy(line);
  copy.push_back('\n');
  parse(copy.data(), copy.data() + copy.size(), true, out);
}

void EventsTextParser::finish() const {
  if (count_ == 0) throw InputError(file_, "no events (the file is empty or holds only comments)");
}

Events parse_events_text(std::string_view text, const std::string& file, int width, int height) {
  Events events;
  // One event per line at most: counting newlines is far cheaper than regrowing a GB vector.
  detail::reserve_events(events, count_lines(text));
  EventsTextParser parser(file, width, height);
  const std::size_t last_newline = text.rfind('\n');
  const std::size_t body_size = last_newline == std::string_view::npos ? 0 : last_newline + 1;
  parser.parse_lines(text.data(), text.data() + body_size, events);
  if (body_size < text.size()) parser.parse_last_line(text.substr(body_size), events);
  parser.finish();
  return events;
}

void append_events_text(std::string& out, const Event* events, std::size_t count) {
  // The longest line: 20 digits, '.', 9 decimals, two 5-digit coordinates, the polarity, spaces.
  constexpr std::size_t kMaxLine = 48;
  const std::size_t start = out.size();
  out.resize(start + count * kMaxLine);
  char* p = out.data() + start;
  // Whole seconds change rarely: format them once per change.
  char whole_text[24];
  std::size_t whole_size = 0;
  std::int64_t whole_cached = -1;
  for (std::size_t i = 0; i < count; ++i) {
    const Event& e = events[i];
    std::uint64_t magnitude;
    if (e.t < 0) {
      *p++ = '-';
      magnitude = static_cast<std::uint64_t>(-(e.t + 1)) + 1;
    } else {
      magnitude = static_cast<std::uint64_t>(e.t);
    }
    const auto whole = static_cast<std::int64_t>(magnitude / kNanosecondsPerSecond);
    auto fraction = static_cast<std::uint32_t>(magnitude % kNanosecondsPerSecond);
    if (whole != whole_cached) {
      whole_size = static_cast<std::size_t>(write_unsigned(whole_text, static_cast<std::uint64_t>(whole)) - whole_text);
      whole_cached = whole;
    }
    std::memcpy(p, whole_text, whole_size);
    p += whole_size;
    *p++ = '.';
    for (int d = 8; d >= 0; --d) {
      p[d] = static_cast<char>('0' + fraction % 10);
      fraction /= 10;
    }
    p += 9;
    *p++ = ' ';
    p = write_unsigned(p, e.x);
    *p++ = ' ';
    p = write_unsigned(p, e.y);
    *p++ = ' ';
    *p++ = static_cast<char>('0' + e.polarity);
    *p++ = '\n';
  }
  out.resize(static_cast<std::size_t>(p - out.data()));
}

}  // namespace es::io
