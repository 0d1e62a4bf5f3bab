#pragma once
// TUM trajectory files: "t px py pz qx qy qz qw" per line, t in seconds, '#' comments allowed.
// ECD's groundtruth.txt and stamped_groundtruth.txt have the same layout, so one reader serves.
#include <filesystem>
#include <string>

#include "es/core/types.hpp"

namespace es::io {

/// Reads a TUM file strictly: 8 numeric fields per line, non-decreasing times, unit quaternions
/// (|q| within 1e-2 of 1, then normalized unless `normalized` is false: the numbers as written).
/// Throws InputError with file and line.
Trajectory read_tum(const std::filesystem::path& path, bool normalized = true);
/// The same from text in memory; `name` stands for the file in errors.
Trajectory parse_tum_text(std::string name, std::string text, bool normalized = true);

/// Formats a trajectory as TUM text (9 decimals for time, 9 for position and quaternion; with
/// `exact`, the shortest form of each number that reads back as the same double).
std::string format_tum(const Trajectory& trajectory, bool header = true, bool exact = false);

/// Writes a trajectory as TUM text, atomically.
void write_tum(const std::filesystem::path& path, const Trajectory& trajectory, bool exact = false);

}  // namespace es::io
