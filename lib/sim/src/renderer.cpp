#include "es/sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace es::sim {

// A rectangle moved into the camera frame for one render; the camera centre is the origin.
struct Renderer::CameraRect {
  Eigen::Vector3d normal, axis_u, axis_v;
  double normal_dot_corner, corner_u, corner_v, extent_u, extent_v;
  const Texture* texture;
  std::uint8_t id;  ///< index in the scene
};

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

void Renderer::prepare(const Eigen::Matrix3d& world_R_cam, const Eigen::Vector3d& p, int first_tile, int last_tile,
                       std::vector<CameraRect>& rects, std::vector<std::uint64_t>& masks) const {
  const Eigen::Matrix3d cam_R_world = world_R_cam.transpose();
  rects.clear();
  masks.assign(static_cast<std::size_t>(last_tile - first_tile + 1), 0);
  for (std::size_t id = 0; id < scene_.rects.size(); ++id) {
    const Rect& rect = scene_.rects[id];
    const Eigen::Vector3d c = cam_R_world * (rect.corner - p);
    const Eigen::Vector3d n = cam_R_world * rect.normal;
    if (!rect.two_sided && n.dot(c) >= 0) continue;  // seen from behind
    CameraRect r{n, cam_R_world * rect.axis_u, cam_R_world * rect.axis_v, n.dot(c), 0, 0, rect.extent_u, rect.extent_v,
                 &scene_.textures[static_cast<std::size_t>(rect.texture)], static_cast<std::uint8_t>(id)};
    r.corner_u = c.dot(r.axis_u);
    r.corner_v = c.dot(r.axis_v);
    // Normalized-plane bounds of the four corners; a corner behind the camera: every tile.
    const Eigen::Vector3d corners[4] = {c, c + r.axis_u * r.extent_u, c + r.axis_v * r.extent_v,
                                        c + r.axis_u * r.extent_u + r.axis_v * r.extent_v};
    int behind = 0;
    double min_x = 1e300, max_x = -1e300, min_y = 1e300, max_y = -1e300;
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
    const std::uint64_t bit = std::uint64_t{1} << rects.size();
    for (int t = first_tile; t <= last_tile; ++t) {
      const TileBounds& b = tiles_[static_cast<std::size_t>(t)];
      if (behind > 0 || (max_x >= b.min_x && min_x <= b.max_x && max_y >= b.min_y && min_y <= b.max_y)) {
        masks[static_cast<std::size_t>(t - first_tile)] |= bit;
      }
    }
    rects.push_back(r);
  }
}

void Renderer::shade_tile(const std::vector<CameraRect>& rects, std::uint64_t tile_mask, int tile, float* out, int stride,
                          std::uint8_t* surface) const {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  tile_rect(tile, x0, y0, x1, y1);
  for (int y = y0; y < y1; ++y) {
    float* row = out + static_cast<std::ptrdiff_t>(y - y0) * stride;
    for (int x = x0; x < x1; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * width_ + x);
      const Eigen::Vector3d& ray = rays_[i];
      std::uint64_t mask = tile_mask;
      double best_t = std::numeric_limits<double>::max(), best_u = 0, best_v = 0, best_denom = 1;
      const CameraRect* best = nullptr;
      while (mask != 0) {
        const int k = __builtin_ctzll(mask);
        mask &= mask - 1;
        const CameraRect& r = rects[static_cast<std::size_t>(k)];
        const double denom = r.normal.dot(ray);
        if (denom == 0) continue;
        const double t = r.normal_dot_corner / denom;
        if (t <= 0 || t >= best_t) continue;
        const double u = t * r.axis_u.dot(ray) - r.corner_u;
        if (u < 0 || u > r.extent_u) continue;
        const double v = t * r.axis_v.dot(ray) - r.corner_v;
        if (v < 0 || v > r.extent_v) continue;
        best_t = t;
        best_u = u;
        best_v = v;
        best_denom = denom;
        best = &r;
      }
      if (surface != nullptr) surface[(y - y0) * (x1 - x0) + (x - x0)] = best == nullptr ? kNoSurface : best->id;
      if (best == nullptr) {
        row[x - x0] = scene_.background_log;
        continue;
      }
      // Footprint: the geometric mean of the pixel's extent along and across the slant.
      const double cosine = std::abs(best_denom) / ray_norm_[i];
      const double footprint = best_t * ray_norm_[i] * pixel_angle_[i] / std::sqrt(std::max(cosine, 0.05));
      row[x - x0] = best->texture->sample(best_u, best_v, footprint);
    }
  }
}

void Renderer::render(const Eigen::Matrix3d& world_R_cam, const Eigen::Vector3d& p, std::vector<float>& log_image) const {
  std::vector<CameraRect> rects;
  std::vector<std::uint64_t> masks;
  prepare(world_R_cam, p, 0, tile_count() - 1, rects, masks);
  log_image.resize(rays_.size());
  for (int tile = 0; tile < tile_count(); ++tile) {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    tile_rect(tile, x0, y0, x1, y1);
    shade_tile(rects, masks[static_cast<std::size_t>(tile)], tile, &log_image[static_cast<std::size_t>(y0 * width_ + x0)], width_,
               nullptr);
  }
}

void Renderer::render_tile(const Eigen::Matrix3d& world_R_cam, const Eigen::Vector3d& p, int tile, float* out,
                           std::uint8_t* surface) const {
  thread_local std::vector<CameraRect> rects;
  thread_local std::vector<std::uint64_t> masks;
  prepare(world_R_cam, p, tile, tile, rects, masks);
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  tile_rect(tile, x0, y0, x1, y1);
  shade_tile(rects, masks[0], tile, out, x1 - x0, surface);
}

}  // namespace es::sim
