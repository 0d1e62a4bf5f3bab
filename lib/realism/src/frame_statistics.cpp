#include "es/realism/frame_statistics.hpp"

#include <stdexcept>

namespace es::realism {

std::vector<std::uint32_t> count_image(const Event* begin, const Event* end, int width, int height) {
  std::vector<std::uint32_t> counts(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  for (const Event* e = begin; e != end; ++e) {
    if (e->x >= width || e->y >= height) throw std::out_of_range("an event lies outside the sensor");
    ++counts[static_cast<std::size_t>(e->y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(e->x)];
  }
  return counts;
}

std::vector<std::size_t> region_sizes(const std::vector<std::uint8_t>& mask, int width, int height) {
  // Flood fill with an explicit stack: each pixel is pushed at most once.
  std::vector<std::uint8_t> seen(mask.size(), 0);
  std::vector<int> stack;
  std::vector<std::size_t> sizes;
  for (int y0 = 0; y0 < height; ++y0) {
    for (int x0 = 0; x0 < width; ++x0) {
      const std::size_t start = static_cast<std::size_t>(y0 * width + x0);
      if (mask[start] == 0 || seen[start] != 0) continue;
      std::size_t size = 0;
      seen[start] = 1;
      stack.push_back(y0 * width + x0);
      while (!stack.empty()) {
        const int i = stack.back();
        stack.pop_back();
        ++size;
        const int x = i % width, y = i / width;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
            const std::size_t j = static_cast<std::size_t>(ny * width + nx);
            if (mask[j] == 0 || seen[j] != 0) continue;
            seen[j] = 1;
            stack.push_back(ny * width + nx);
          }
        }
      }
      sizes.push_back(size);
    }
  }
  return sizes;
}

double pixel_weighted_mean_size(const std::vector<std::size_t>& sizes) {
  double sum = 0, sum_sq = 0;
  for (const std::size_t s : sizes) {
    sum += static_cast<double>(s);
    sum_sq += static_cast<double>(s) * static_cast<double>(s);
  }
  return sum > 0 ? sum_sq / sum : 0.0;
}

WindowFigures window_figures(const Event* begin, const Event* end, int width, int height) {
  WindowFigures f;
  f.events = static_cast<std::size_t>(end - begin);
  if (f.events == 0) return f;
  f.t_first = begin->t;
  f.t_last = (end - 1)->t;
  if (f.t_last > f.t_first) f.event_rate_hz = static_cast<double>(f.events - 1) / to_seconds(f.t_last - f.t_first);
  const std::vector<std::uint32_t> counts = count_image(begin, end, width, height);
  std::vector<std::uint8_t> mask(counts.size());
  std::size_t active = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    mask[i] = counts[i] > 0 ? 1 : 0;
    active += mask[i];
  }
  std::size_t on = 0;
  for (const Event* e = begin; e != end; ++e) on += e->polarity ? 1 : 0;
  f.events_per_active_pixel = static_cast<double>(f.events) / static_cast<double>(active);
  f.active_fraction = static_cast<double>(active) / static_cast<double>(counts.size());
  f.region_size_px = pixel_weighted_mean_size(region_sizes(mask, width, height));
  f.on_share = static_cast<double>(on) / static_cast<double>(f.events);
  return f;
}

}  // namespace es::realism
