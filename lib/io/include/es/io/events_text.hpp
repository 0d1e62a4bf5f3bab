#pragma once
// The text form of events.txt ("t x y p" per line, t in seconds) in both directions, fast: the
// reader parses tens of millions of events per second and the writer formats as many. Both work on
// memory so that files (mmap), tests and benchmarks share them; read_events() in sequence.hpp adds
// the file and the binary cache.
#include <string>
#include <string_view>

#include "es/core/types.hpp"

namespace es::io {

/// Parses the whole content of an events.txt. `file` names it in errors. x must lie in [0,width),
/// y in [0,height), p be 0 or 1, times be non-decreasing; blank lines and '#' comments are skipped.
/// A last line without a newline is accepted when complete and reported as truncated otherwise.
/// Throws InputError naming file, line, text and expectation; an empty file is an error too.
Events parse_events_text(std::string_view text, const std::string& file, int width, int height);

/// The same parser fed piece by piece (read_events reads files in blocks): whole lines first, in
/// file order, then the last line if it has no newline, then finish().
class EventsTextParser {
 public:
  /// Appends to `events`, which must outlive the parser.
  EventsTextParser(std::string file, int width, int height, Events& events);
  /// Lines in [begin, end); end[-1] must be '\n'.
  void parse_lines(const char* begin, const char* end);
  /// The file's last line when it lacks a newline (without it).
  void parse_last_line(std::string_view line);
  /// Throws InputError when no event was found.
  void finish() const;

 private:
  std::string file_;
  int width_;
  int height_;
  Events& events_;
  std::size_t line_number_ = 0;
};

/// Appends events as "t x y p\n" lines, t with exactly 9 decimals so that parsing gives back the
/// same nanoseconds.
void append_events_text(std::string& out, const Event* events, std::size_t count);

}  // namespace es::io
