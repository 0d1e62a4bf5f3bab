#include "es/sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace es::sim {

Renderer::Renderer(const PinholeRadtan& camera, const Scene& scene)
    : width_(camera.width), height_(camera.height), scene_(scene) {
  tiles_x_ = (width_ + kTile - 1) / kTile;
  tiles_y_ = (height_ + kTile - 1) / kTile;
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  rays_.resize(n);
  ray_norm_.resize(n);
  pixel_angle_.resize(n);
  tiles_.assign(static_cast<std::size_t>(tiles_x_ * tiles_y_),
                {std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                 -std::numeric_limits<double>::max()});
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const Eigen::Vector2d m = camera.pixel_to_normalized(Eigen::Vector2d(x, y));
      const std::size_t i = static_cast<std::size_t>(y * width_ + x);
      rays_[i] = Eigen::Vector3d(m.x(), m.y(), 1.0);
      ray_norm_[i] = rays_[i].norm();
      // Angular size: the geometric mean of the angles to the next pixel right and down.
      const Eigen::Vector3d r = rays_[i].normalized();
      const Eigen::Vector2d mx = camera.pixel_to_normalized(Eigen::Vector2d(x + 1, y));
      const Eigen::Vector2d my = camera.pixel_to_normalized(Eigen::Vector2d(x, y + 1));
      const double ax = std::acos(std::clamp(r.dot(Eigen::Vector3d(mx.x(), mx.y(), 1).normalized()), -1.0, 1.0));
      const double ay = std::acos(std::clamp(r.dot(Eigen::Vector3d(my.x(), my.y(), 1).normalized()), -1.0, 1.0));
      pixel_angle_[i] = std::sqrt(ax * ay);
      // Tile bounds grow by more than half a pixel so that culling stays conservative.
      TileBounds& tile = tiles_[static_cast<std::size_t>((y / kTile) * tiles_x_ + x / kTile)];
      for (const Eigen::Vector2d& corner : {camera.pixel_to_normalized(Eigen::Vector2d(x - 0.6, y - 0.6)),
                                            camera.pixel_to_normalized(Eigen::Vector2d(x + 0.6, y + 0.6)),
                                            camera.pixel_to_normalized(Eigen::Vector2d(x - 0.6, y + 0.6)),
                                            camera.pixel_to_normalized(Eigen::Vector2d(x + 0.6, y - 0.6))}) {
        tile.min_x = std::min(tile.min_x, corner.x());
        tile.max_x = std::max(tile.max_x, corner.x());
        tile.min_y = std::min(tile.min_y, corner.y());
        tile.max_y = std::max(tile.max_y, corner.y());
      }
    }
  }
}

void Renderer::tile_rect(int tile, int& x0, int& y0, int& x1, int& y1) const {
  x0 = (tile % tiles_x_) * kTile;
  y0 = (tile / tiles_x_) * kTile;
  x1 = std::min(width_, x0 + kTile);
  y1 = std::min(height_, y0 + kTile);
}

void Renderer::prepare(const Eigen::Matrix3d& world_R_cam, const Eigen::Vector3d& p, Frame& frame, double t_s) const {
  const Eigen::Matrix3d cam_R_world = world_R_cam.transpose();
  // Each moving body's pose in the camera frame: cam_R_body, cam_p_body.
  std::vector<Eigen::Matrix3d>& body_R = frame.body_R;
  std::vector<Eigen::Vector3d>& body_p = frame.body_p;
  body_R.resize(scene_.bodies.size());
  body_p.resize(scene_.bodies.size());
  for (std::size_t b = 0; b < scene_.bodies.size(); ++b) {
    Eigen::Matrix3d R;
    Eigen::Vector3d q;
    scene_.bodies[b].pose(t_s, R, q);
    body_R[b] = cam_R_world * R;
    body_p[b] = cam_R_world * (q - p);
  }
  const std::size_t count = scene_.rects.size();
  frame.rects.resize(count);
  // Every rectangle's bounds are written below (empty where it is not seen).
  frame.bounds.min_x.resize(count);
  frame.bounds.max_x.resize(count);
  frame.bounds.min_y.resize(count);
  frame.bounds.max_y.resize(count);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (std::size_t id = 0; id < count; ++id) {
    frame.bounds.min_x[id] = kInf;
    frame.bounds.max_x[id] = -kInf;
    frame.bounds.min_y[id] = kInf;
    frame.bounds.max_y[id] = -kInf;
    const Rect& rect = scene_.rects[id];
    const bool moving = rect.body >= 0;
    const Eigen::Matrix3d& R = moving ? body_R[static_cast<std::size_t>(rect.body)] : cam_R_world;
    const Eigen::Vector3d c = moving ? Eigen::Vector3d(R * rect.corner + body_p[static_cast<std::size_t>(rect.body)])
                                     : Eigen::Vector3d(cam_R_world * (rect.corner - p));
    const Eigen::Vector3d n = R * rect.normal;
    if (!rect.two_sided && n.dot(c) >= 0) continue;  // seen from behind
    CameraRect r{n, R * rect.axis_u, R * rect.axis_v, n.dot(c), 0, 0, rect.extent_u, rect.extent_v,
                 &scene_.textures[static_cast<std::size_t>(rect.texture)], static_cast<std::uint8_t>(id)};
    r.corner_u = c.dot(r.axis_u);
    r.corner_v = c.dot(r.axis_v);
    const Eigen::Vector3d corners[4] = {c, c + r.axis_u * r.extent_u, c + r.axis_v * r.extent_v,
                                        c + r.axis_u * r.extent_u + r.axis_v * r.extent_v};
    double min_x = kInf, max_x = -kInf, min_y = kInf, max_y = -kInf;
    int behind = 0;
    for (const auto& k : corners) {
      if (k.z() <= 1e-3) {
        ++behind;
        continue;
      }
      min_x = std::min(min_x, k.x() / k.z());
      max_x = std::max(max_x, k.x() / k.z());
      min_y = std::min(min_y, k.y() / k.z());
      max_y = std::max(max_y, k.y() / k.z());
    }
    if (behind == 4) continue;
    if (behind > 0) min_x = min_y = -kInf, max_x = max_y = kInf;  // a corner behind the camera: bounds unknown, every tile
    frame.rects[id] = r;
    frame.bounds.min_x[id] = min_x;
    frame.bounds.max_x[id] = max_x;
    frame.bounds.min_y[id] = min_y;
    frame.bounds.max_y[id] = max_y;
  }
}

void Renderer::RectBounds::clear(std::size_t count) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  min_x.assign(count, kInf);
  max_x.assign(count, -kInf);
  min_y.assign(count, kInf);
  max_y.assign(count, -kInf);
}

namespace {
// a[k] = min(a[k], b[k]) (or max) over n values: separate arrays, so the loop vectorizes.
void min_into(double* __restrict a, const double* __restrict b, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) a[k] = std::min(a[k], b[k]);
}
void max_into(double* __restrict a, const double* __restrict b, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) a[k] = std::max(a[k], b[k]);
}
}  // namespace

void Renderer::RectBounds::include(const RectBounds& other) {
  const std::size_t n = min_x.size();
  min_into(min_x.data(), other.min_x.data(), n);
  max_into(max_x.data(), other.max_x.data(), n);
  min_into(min_y.data(), other.min_y.data(), n);
  max_into(max_y.data(), other.max_y.data(), n);
}

std::uint64_t Renderer::tile_mask(const RectBounds& bounds, int tile, std::uint64_t candidates) const {
  const TileBounds& b = tiles_[static_cast<std::size_t>(tile)];
  // Branch-free tests: whether a rectangle meets the tile is close to a coin toss.
  auto meets = [&](std::size_t k) {
    return static_cast<std::uint64_t>((bounds.max_x[k] >= b.min_x) & (bounds.min_x[k] <= b.max_x) & (bounds.max_y[k] >= b.min_y) &
                                      (bounds.min_y[k] <= b.max_y));
  };
  std::uint64_t mask = 0;
  if (candidates == ~std::uint64_t{0}) {
    for (std::size_t k = 0; k < bounds.min_x.size(); ++k) mask |= meets(k) << k;
    return mask;
  }
  while (candidates != 0) {
    const int k = __builtin_ctzll(candidates);
    candidates &= candidates - 1;
    mask |= meets(static_cast<std::size_t>(k)) << k;
  }
  return mask;
}

float Renderer::shade(const Frame& frame, std::uint64_t mask, int x, int y, std::uint8_t& surface) const {
  const std::size_t i = static_cast<std::size_t>(y * width_ + x);
  const Eigen::Vector3d& ray = rays_[i];
  // The nearest hit with t below the largest double, the lowest scene index among equal t. The
  // rectangles are tried from the highest index down: scenes are built back to front (walls and
  // desk first, boxes and the person on them), so the nearest tends to come first and the ones it
  // hides stop at the t test. Hence t <= best_t (a tie goes to the lower index, tried later) and
  // best_t starting just below the largest double.
  double best_t = std::nextafter(std::numeric_limits<double>::max(), 0.0), best_u = 0, best_v = 0, best_denom = 1;
  const CameraRect* best = nullptr;
  while (mask != 0) {
    const int k = __builtin_clzll(mask) ^ 63;  // 63 - clz, which GCC reads as one bsr
    mask ^= std::uint64_t{1} << k;
    const CameraRect& r = frame.rects[static_cast<std::size_t>(k)];
    double t = 0, u = 0, v = 0, denom = 0;
    if (!hit(r, ray, best_t, t, u, v, denom)) continue;
    best_t = t;
    best_u = u;
    best_v = v;
    best_denom = denom;
    best = &r;
  }
  if (best == nullptr) {
    surface = kNoSurface;
    return scene_.background_log;
  }
  surface = best->id;
  // Footprint: the geometric mean of the pixel's extent along and across the slant.
  const double cosine = std::abs(best_denom) / ray_norm_[i];
  const double footprint = best_t * ray_norm_[i] * pixel_angle_[i] / std::sqrt(std::max(cosine, 0.05));
  return best->texture->sample(best_u, best_v, footprint);
}

void Renderer::render(const Eigen::Matrix3d& world_R_cam, const Eigen::Vector3d& p, std::vector<float>& log_image, double t_s) const {
  Frame frame;
  prepare(world_R_cam, p, frame, t_s);
  log_image.resize(rays_.size());
  for (int tile = 0; tile < tile_count(); ++tile) {
    const std::uint64_t mask = tile_mask(frame, tile);
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    tile_rect(tile, x0, y0, x1, y1);
    std::uint8_t surface = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) log_image[static_cast<std::size_t>(y * width_ + x)] = shade(frame, mask, x, y, surface);
  }
}

void Renderer::render_tile(const Eigen::Matrix3d& world_R_cam, const Eigen::Vector3d& p, int tile, float* out,
                           std::uint8_t* surface, double t_s) const {
  Frame frame;
  prepare(world_R_cam, p, frame, t_s);
  const std::uint64_t mask = tile_mask(frame, tile);
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  tile_rect(tile, x0, y0, x1, y1);
  std::uint8_t seen = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const std::size_t j = static_cast<std::size_t>((y - y0) * (x1 - x0) + (x - x0));
      out[j] = shade(frame, mask, x, y, seen);
      if (surface != nullptr) surface[j] = seen;
    }
  }
}

}  // namespace es::sim
