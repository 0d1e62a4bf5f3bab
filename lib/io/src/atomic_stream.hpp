#pragma once
// The io writers' atomic file is core's (es/core/atomic_file.hpp): one implementation of temp
// file, fsync, rename and directory fsync.
#include "es/core/atomic_file.hpp"

namespace es::io::detail {

using AtomicStream = es::AtomicFile;

}  // namespace es::io::detail
