#pragma once
// Events flowing from a file in batches: the one interface every reader (events.txt, a zip entry, a
// bag topic, the binary cache) implements, so that nothing needs a whole sequence in memory.
#include <cstddef>
#include <memory>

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

/// The events of a stream, in order, all in memory (es-accumulate and tests; the estimator streams).
Events collect_events(EventStream& stream);

/// A stream over events already in memory (which must outlive it), `batch` events at a time
/// (at least 1): what in-memory callers and tests hand to stream consumers.
std::unique_ptr<EventStream> memory_event_stream(const Events& events, std::size_t batch = std::size_t{1} << 16);

}  // namespace es::io
