#pragma once
// The rendered world: textured rectangles (walls, floors, faces of boxes), each carrying a
// log-intensity texture with its mip pyramid. Illumination and face shading are baked into the
// textures in the log domain (log(albedo * light) = log albedo + log light), so the renderer never
// calls log() per pixel.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace es::sim {

/// A log-intensity texture over a rectangle of size_u x size_v metres, with its mip pyramid
/// (level k has texels of texel_m * 2^k). Sampling is trilinear, clamped at the borders.
struct Texture {
  std::vector<cv::Mat1f> levels;
  double texel_m = 0.002;
  /// What sample() reads of level k, ready to use (make_texture fills it; `levels` must not
  /// change afterwards: `data` points into them).
  struct Mip {
    const float* data;
    std::ptrdiff_t row;      ///< floats from one row to the next
    float max_x, max_y;      ///< cols - 1, rows - 1 (adjacent: sample() reads them as a pair)
    int last_x0, last_y0;    ///< the last texel a bilinear cell starts at (cols - 2, rows - 2, >= 0; a pair too)
    int next_x;              ///< 1, or 0 for a level one texel wide
    std::ptrdiff_t next_y;   ///< row, or 0 for a level one texel high
    float inverse_texel;     ///< 1 / (texel size of level k)
    float half;              ///< 0.5 / 2^k
  };
  std::vector<Mip> mips;
  int top = 0;          ///< the last level: levels.size() - 1
  int last_k = 0;       ///< the last level a blend starts at: max(top - 1, 0)
  float top_f = 0.0f;   ///< top as a float
  /// Log intensity at (u, v) metres from the rectangle's corner for a pixel footprint in metres.
  float sample(double u, double v, double footprint_m) const;
};

/// A rectangle: corner + u_extent * axis_u + v_extent * axis_v, facing along normal.
struct Rect {
  Eigen::Vector3d corner, axis_u, axis_v, normal;
  double extent_u = 1, extent_v = 1;
  int texture = 0;
  bool two_sided = true;  ///< false: culled when seen from behind (faces of boxes)
  int body = -1;          ///< >= 0: given in the frame of Scene::bodies[body], which moves
};

/// A rigid body moving on its own (the person in the dynamic scenes): a smooth path of sums of
/// sinusoids about a rest position, drawn from the scene's seed. Its rectangles are given in the
/// body frame (z up); at time t the body frame sits at rest + (x, y, z)(t), turned by
/// rest_yaw + yaw(t) about z.
struct MovingBody {
  struct Harmonic {
    double amplitude = 0, frequency_hz = 0, phase = 0;
  };
  Eigen::Vector3d rest = Eigen::Vector3d::Zero();
  double rest_yaw = 0;
  std::vector<Harmonic> x, y, z, yaw;  ///< metres (x, y, z) and radians (yaw)
  /// world_R_body and world_p_body at t seconds of the motion's time.
  void pose(double t_s, Eigen::Matrix3d& R, Eigen::Vector3d& p) const;
};

struct Scene {
  std::vector<Rect> rects;
  std::vector<Texture> textures;
  std::vector<MovingBody> bodies;
  float background_log = -1.0f;  ///< log intensity where no rectangle is hit
};

/// What a scene is made of; build_scene() draws it procedurally from the seed.
struct SceneSettings {
  std::string type = "poster";  ///< shapes | poster | boxes | desk | dot
  bool hdr = false;             ///< bake a light whose intensity spans three orders of magnitude
  double distance_m = 1.5;      ///< from the base camera to the wall (shapes, poster) or scene centre
  double texel_m = 0.002;
  double texture_contrast = 1.0;  ///< scales the log-intensity variation of the textures
  bool person = false;            ///< desk: a person seated at the desk, moving
  Eigen::Vector3d dot_position = Eigen::Vector3d(0, 1.5, 0);  ///< "dot": one dark disk on a white wall
  double dot_radius_m = 0.01;
};

/// The scene and the base camera pose from which it is seen (camera at base_position looking at
/// base_target); world z is up, gravity along -z.
struct BuiltScene {
  Scene scene;
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d base_target = Eigen::Vector3d(0, 1, 0);
};

BuiltScene build_scene(const SceneSettings& settings, std::uint64_t seed);

/// Builds the pyramid of a level-0 log-intensity image.
Texture make_texture(cv::Mat1f level0, double texel_m);

/// The shapes of the ECD's shapes scene, as its event windows show them (DEVELOPERS.md, "The
/// realism report's region size"): 0 ellipse (semi-axes 1, 0.6), 1 bar (4 x 1.4), 2 triangle, 3 a
/// triangle's thick outline (its inside, a triangle of half the size, in `paper`), 4 hexagon and 5
/// pentagon (circumradius 0.85), 6 five-pointed star (inner radius 0.45), 7 six-pointed star (0.55),
/// 8 chevron, 9 arrow, 10 a disc (radius 0.8) with a wedge of 70 degrees cut out, 11 circle (0.85);
/// lengths in units of `radius` texels. Filled in `grey` (0-1) about `centre` (texels), turned by
/// `angle` radians; not anti-aliased (the lens blur is applied after).
constexpr int kEcdShapeKinds = 12;
void draw_ecd_shape(cv::Mat1b& image, int kind, const cv::Point2d& centre, double radius, double angle, double grey,
                    double paper);

/// Scales the grey levels of a print about their mean so that its fine detail (the image less its
/// Gaussian blur of sigma_texels; its sd) becomes target_sd, the gain held to [0.4, 2.5]; rounded
/// and saturated to 8 bits.
void equalize_print_detail(cv::Mat1b& image, double target_sd, double sigma_texels);

}  // namespace es::sim
