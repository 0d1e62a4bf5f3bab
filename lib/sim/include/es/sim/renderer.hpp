#pragma once
// Ray casting of a Scene through the DAVIS camera: one ray per pixel centre, through the
// camera's distortion (the rays are the undistorted bearings of the raw pixels), so the
// rendered image is what the sensor sees. Output is log intensity per pixel.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "es/core/camera.hpp"
#include "es/sim/scene.hpp"

namespace es::sim {

class Renderer {
 public:
  Renderer(const PinholeRadtan& camera, const Scene& scene);

  /// Log intensity of every pixel (row-major, width * height) for camera pose world_R_cam, p.
  void render(const Eigen::Matrix3d& world_R_cam, const Eigen::Vector3d& p, std::vector<float>& log_image) const;

  /// Square tiles of kTile x kTile pixels (clipped at the image border), row-major.
  static constexpr int kTile = 8;
  int tile_count() const { return tiles_x_ * tiles_y_; }
  /// Pixel range of a tile: [x0, x1) x [y0, y1).
  void tile_rect(int tile, int& x0, int& y0, int& x1, int& y1) const;
  /// Renders only one tile, into `out` (row-major over the tile's pixels). `surface`, if given,
  /// receives the index of the rectangle each pixel sees (kNoSurface for the background).
  void render_tile(const Eigen::Matrix3d& world_R_cam, const Eigen::Vector3d& p, int tile, float* out,
                   std::uint8_t* surface = nullptr) const;
  static constexpr std::uint8_t kNoSurface = 255;

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct TileBounds {
    double min_x, max_x, min_y, max_y;  ///< normalized-plane bounds of the tile's rays
  };
  int width_, height_, tiles_x_, tiles_y_;
  const Scene& scene_;
  std::vector<Eigen::Vector3d> rays_;   ///< (x, y, 1) per pixel, camera frame
  std::vector<double> ray_norm_;        ///< |ray|
  std::vector<double> pixel_angle_;     ///< angular size of the pixel, radians
  std::vector<TileBounds> tiles_;

  struct CameraRect;
  /// The scene's rectangles in the camera frame that can be seen, with a mask of those that may
  /// cover each tile in [first_tile, last_tile].
  void prepare(const Eigen::Matrix3d& world_R_cam, const Eigen::Vector3d& p, int first_tile, int last_tile,
               std::vector<CameraRect>& rects, std::vector<std::uint64_t>& masks) const;
  void shade_tile(const std::vector<CameraRect>& rects, std::uint64_t mask, int tile, float* out, int stride,
                  std::uint8_t* surface) const;
};

}  // namespace es::sim
