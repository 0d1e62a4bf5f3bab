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

/// The same parser fed piece by piece (files and zip entries are read in blocks): whole lines first,
/// in file order, then the last line if it has no newline, then finish(). Each call appends to the
/// vector it is given, which may be a fresh batch each time: order is checked across calls.
class EventsTextParser {
 public:
  EventsTextParser(std::string file, int width, int height);
  /// Lines in [begin, end); end[-1] must be '\n'.
  void parse_lines(const char* begin, const char* end, Events& out);
  /// The file's last line when it lacks a newline (without it).
  void parse_last_line(std::string_view line, Events& out);
  /// Throws InputError when no event was found.
  void finish() const;
  std::size_t events_parsed() const { return count_; }

 private:
  void parse(const char* begin, const char* end, bool last_without_newline, Events& out);
  std::string file_;
  int width_;
  int height_;
  std::size_t line_number_ = 0;
  std::size_t count_ = 0;
  Nanoseconds previous_t_;
};

/// Appends events as "t x y p\n" lines, t with exactly 9 decimals so that parsing gives back the
/// same nanoseconds.
void append_events_text(std::string& out, const Event* events, std::size_t count);

}  // namespace es::io
