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

  /// Log intensity of every pixel (row-major, width * height) for camera pose world_R_cam, p, at
  /// t_s seconds of the motion's time (where the scene's moving bodies are).
  void render(const Eigen::Matrix3d& world_R_cam, const Eigen::Vector3d& p, std::vector<float>& log_image, double t_s = 0) const;

  /// Square tiles of kTile x kTile pixels (clipped at the image border), row-major.
  static constexpr int kTile = 8;
  int tile_count() const { return tiles_x_ * tiles_y_; }
  int tile_of(int x, int y) const { return (y / kTile) * tiles_x_ + x / kTile; }
  /// Pixel range of a tile: [x0, x1) x [y0, y1).
  void tile_rect(int tile, int& x0, int& y0, int& x1, int& y1) const;
  /// Renders only one tile, into `out` (row-major over the tile's pixels). `surface`, if given,
  /// receives the index of the rectangle each pixel sees (kNoSurface for the background).
  void render_tile(const Eigen::Matrix3d& world_R_cam, const Eigen::Vector3d& p, int tile, float* out,
                   std::uint8_t* surface = nullptr, double t_s = 0) const;
  static constexpr std::uint8_t kNoSurface = 255;

  /// A rectangle moved into the camera frame for one pose; the camera centre is the origin.
  struct CameraRect {
    Eigen::Vector3d normal, axis_u, axis_v;
    double normal_dot_corner, corner_u, corner_v, extent_u, extent_v;
    const Texture* texture;
    std::uint8_t id;  ///< index in the scene
  };
  /// Normalized-plane bounds of the scene's rectangles, by scene index: those of the corners;
  /// unbounded for a rectangle with a corner behind the camera, empty for one not seen.
  struct RectBounds {
    std::vector<double> min_x, max_x, min_y, max_y;
    void clear(std::size_t count);        ///< every rectangle empty
    void include(const RectBounds& other);  ///< grow to hold `other` too (a union over poses)
  };
  /// The scene as seen from one pose, by scene index: rects[k] is rectangle k in the camera frame
  /// (meaningless where bounds say it is not seen).
  struct Frame {
    std::vector<CameraRect> rects;
    RectBounds bounds;
    std::vector<Eigen::Matrix3d> body_R;  ///< the moving bodies in the camera frame: cam_R_body
    std::vector<Eigen::Vector3d> body_p;  ///< cam_p_body
  };
  /// The moving bodies are placed at t_s seconds of the motion's time.
  void prepare(const Eigen::Matrix3d& world_R_cam, const Eigen::Vector3d& p, Frame& frame, double t_s = 0) const;
  /// Bit k set: rectangle k may cover some pixel of the tile. Only the bits of `candidates` are
  /// tested: passing a mask of the tile from bounds that hold these (a union over poses) gives the
  /// same mask, sooner.
  std::uint64_t tile_mask(const RectBounds& bounds, int tile, std::uint64_t candidates = ~std::uint64_t{0}) const;
  std::uint64_t tile_mask(const Frame& frame, int tile, std::uint64_t candidates = ~std::uint64_t{0}) const {
    return tile_mask(frame.bounds, tile, candidates);
  }
  /// Whether `ray` (camera frame, from the centre) meets rectangle `r` in front of the camera and
  /// no farther than `nearest` (in units of the ray; a tie counts, so callers that want the lower
  /// index of equal hits try the rectangles from the highest index down, as shade() does): the hit
  /// is t * ray, at (u, v) on the rectangle; denom is the ray's dot product with its normal.
  static bool hit(const CameraRect& r, const Eigen::Vector3d& ray, double nearest, double& t, double& u, double& v,
                  double& denom) {
    denom = r.normal.dot(ray);
    // A ray along the plane (denom +-0) gives t = +-inf or NaN, which this test rejects too, as
    // long as `nearest` is finite.
    t = r.normal_dot_corner / denom;
    if (!(t > 0 && t <= nearest)) return false;
    u = t * r.axis_u.dot(ray) - r.corner_u;
    if (u < 0 || u > r.extent_u) return false;
    v = t * r.axis_v.dot(ray) - r.corner_v;
    return !(v < 0 || v > r.extent_v);
  }
  /// Log intensity of one pixel, looking only at the rectangles of `mask`.
  float shade(const Frame& frame, std::uint64_t mask, int x, int y, std::uint8_t& surface) const;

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
};

}  // namespace es::sim
