#pragma once
// Figures of an N-event window that say how a scene looks to an event camera, for comparing a
// twin with a real recording:
//   event rate            (N - 1) / (t_last - t_first) of the window, events per second
//   events per active px  N / number of pixels with at least one event
//   active fraction       active pixels / (width * height)
//   region size           pixel-weighted mean size of the 8-connected regions of active pixels,
//                         sum(s^2) / sum(s): the size of the region an active pixel lies in, on
//                         average (long connected edges give large values, speckle small ones)
//   ON share              ON events / N
#include <cstdint>
#include <vector>

#include "es/core/types.hpp"

namespace es::realism {

struct WindowFigures {
  std::size_t events = 0;
  Nanoseconds t_first = 0, t_last = 0;
  double event_rate_hz = 0;
  double events_per_active_pixel = 0;
  double active_fraction = 0;
  double region_size_px = 0;
  double on_share = 0;
};

/// Events per pixel (row-major, width * height) of [begin, end); every event must lie inside.
std::vector<std::uint32_t> count_image(const Event* begin, const Event* end, int width, int height);

/// Sizes of the 8-connected regions of the non-zero pixels of `mask` (row-major), in the order of
/// their first pixel in raster order.
std::vector<std::size_t> region_sizes(const std::vector<std::uint8_t>& mask, int width, int height);

/// sum(s^2) / sum(s) over `sizes`; 0 when there are none.
double pixel_weighted_mean_size(const std::vector<std::size_t>& sizes);

/// The figures of the events [begin, end) (sorted by time), taken as one window.
WindowFigures window_figures(const Event* begin, const Event* end, int width, int height);

}  // namespace es::realism
