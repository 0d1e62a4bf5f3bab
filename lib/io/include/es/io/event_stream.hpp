#pragma once
// Events flowing from a file in batches: the one interface every reader (events.txt, a zip entry, a
// bag topic, the binary cache) implements, so that nothing needs a whole sequence in memory.
#include <cstddef>

#include "es/core/types.hpp"

namespace es::io {

/// Events in time order, a batch at a time. Memory is one batch (plus the reader's block buffer)
/// whatever the length of the stream.
class EventStream {
 public:
  virtual ~EventStream() = default;
  /// Replaces `batch` with the next events (at most a few hundred thousand); returns false, with
  /// `batch` empty, at the end. Throws InputError on bad data, before handing any of it out.
  virtual bool next(Events& batch) = 0;
  /// About how many events the whole stream holds (at least as many, where known), 0 if unknown:
  /// collecting them then reserves once instead of regrowing gigabytes.
  virtual std::size_t size_hint() const { return 0; }
};

/// The events of a stream, in order, all in memory (what read_sequence gives the estimator).
Events collect_events(EventStream& stream);

}  // namespace es::io
