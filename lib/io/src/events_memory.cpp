#include "events_memory.hpp"

#include <sys/mman.h>

#include <cstdint>

namespace es::io::detail {

void reserve_events(Events& events, std::size_t count) {
  events.reserve(count);
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  const auto begin = reinterpret_cast<std::uintptr_t>(events.data());
  const std::uintptr_t end = begin + events.capacity() * sizeof(Event);
  const std::uintptr_t aligned_begin = (begin + kHugePage - 1) & ~(kHugePage - 1);
  const std::uintptr_t aligned_end = end & ~(kHugePage - 1);
  // Advice only: when the kernel declines, the storage is simply backed by small pages.
  if (aligned_end > aligned_begin) {
    ::madvise(reinterpret_cast<void*>(aligned_begin), aligned_end - aligned_begin, MADV_HUGEPAGE);
  }
}

}  // namespace es::io::detail
