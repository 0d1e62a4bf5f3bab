#pragma once
// Draws: one run of the estimator on event frames is one draw of a chaotic process, so a setting is
// judged over several. A draw is the same run with the start of the frame clock moved within one
// frame period (event frames; with slicing by number the window's first event moves with it), or
// the estimator started at image k (the rendered images have no frame clock of es's own). No
// setting fixes that phase, so no draw is privileged; es-sweep and es-vio share these.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "es/core/types.hpp"

namespace es::vio {

struct RunOptions;

/// The draws' offsets as fractions of a frame period, in [0, 1): k/N for seed 0, else N uniform
/// values from std::mt19937_64(seed) (the same for every cell and sequence).
std::vector<double> draw_fractions(std::size_t draws, std::uint64_t seed);

/// The frame clock's offset of a draw at `fraction` of the period of `frame_rate_hz`, rounded down
/// to the nanosecond.
Nanoseconds draw_offset_ns(double fraction, double frame_rate_hz);

/// Sets draw `index` of `draws` (seed `seed`) on `options`: the frame clock's offset for event
/// frames at `frame_rate_hz`, the first image for images. Throws std::invalid_argument for an
/// index not below `draws`.
void set_draw(RunOptions& options, std::size_t index, std::size_t draws, std::uint64_t seed, double frame_rate_hz);

}  // namespace es::vio
