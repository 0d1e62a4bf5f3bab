#pragma once
// TUM trajectory files: "t px py pz qx qy qz qw" per line, t in seconds, '#' comments allowed.
// ECD's groundtruth.txt and stamped_groundtruth.txt have the same layout, so one reader serves.
#include <filesystem>

#include "es/core/types.hpp"

namespace es::io {

/// Reads a TUM file strictly: 8 numeric fields per line, non-decreasing times, unit quaternions
/// (|q| within 1e-2 of 1, then normalized). Throws InputError with file and line.
Trajectory read_tum(const std::filesystem::path& path);

/// Formats a trajectory as TUM text (9 decimals for time, 9 for position and quaternion).
std::string format_tum(const Trajectory& trajectory, bool header = true);

/// Writes a trajectory as TUM text, atomically.
void write_tum(const std::filesystem::path& path, const Trajectory& trajectory);

}  // namespace es::io
