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

/// Appends events as "t x y p\n" lines, t with exactly 9 decimals so that parsing gives back the
/// same nanoseconds.
void append_events_text(std::string& out, const Event* events, std::size_t count);

}  // namespace es::io
