#pragma once
// Results are written whole or not at all: to a temporary file beside the target, flushed to disk,
// then renamed over it. A killed process leaves either the old file or the new one, never half.
#include <filesystem>
#include <string_view>

namespace es {

/// Writes `content` to `path` atomically (temp file, fsync, rename). Throws std::runtime_error.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace es
