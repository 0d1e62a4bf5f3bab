#pragma once
// Room for many events at once. Fresh memory is expensive to touch page by page (on a VM each 4 KB
// page may fault through to the host), so large event vectors ask for transparent huge pages.
#include <cstddef>

#include "es/core/types.hpp"

namespace es::io::detail {

/// events.reserve(count), then advises the kernel to back the new storage with huge pages.
void reserve_events(Events& events, std::size_t count);

}  // namespace es::io::detail
