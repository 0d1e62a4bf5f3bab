#include <gtest/gtest.h>

#include <cmath>

#include "es/sim/scene.hpp"

namespace {

// The spread (max - min) of a rectangle's level-0 log texture.
double log_spread(const es::sim::BuiltScene& built, std::size_t rect) {
  double lo = 0, hi = 0;
  cv::minMaxLoc(built.scene.textures[static_cast<std::size_t>(built.scene.rects[rect].texture)].levels[0], &lo, &hi);
  return hi - lo;
}

es::sim::BuiltScene scene(const std::string& type, double contrast) {
  es::sim::SceneSettings settings;
  settings.type = type;
  settings.distance_m = 1.5;
  settings.texture_contrast = contrast;
  return es::sim::build_scene(settings, 302);
}

}  // namespace

// The boxes scene's room wall (rectangle 1, after the floor) is printed at half the prints'
// contrast. Albedos lie in [0, 1] and the textures are log(albedo + 0.03) scaled about their mean
// by the contrast, so the wall's spread cannot exceed 0.5 c (log 1.03 - log 0.03) = 0.5 c 3.536,
// whatever photographs it shows; the floor's prints (black and white in the sample photographs) go
// beyond it. The desk scene's wall, the same code, is plain: a tenth of the prints' contrast, as
// the real dynamic_rotation window shows it.
TEST(BoxesScene, TheRoomWallHasHalfThePrintsContrast) {
  const double c = 0.84;
  const double half_range = 0.5 * c * (std::log(1.03) - std::log(0.03));
  const auto boxes = scene("boxes", c);
  ASSERT_NEAR(boxes.scene.rects[1].corner.y(), 1.5 + 0.9, 1e-12);  // the wall, 0.9 m behind the scene centre
  EXPECT_LE(log_spread(boxes, 1), half_range + 1e-5);
  EXPECT_GT(log_spread(boxes, 1), 0.6 * half_range);  // still a textured wall
  EXPECT_GT(log_spread(boxes, 0), half_range * 1.2);  // the floor
  const auto desk = scene("desk", c);
  ASSERT_NEAR(desk.scene.rects[1].corner.y(), 1.5 + 0.7, 1e-12);
  EXPECT_LE(log_spread(desk, 1), 0.1 * c * (std::log(1.03) - std::log(0.03)) + 1e-5);
  EXPECT_GT(log_spread(desk, 1), 0.0);
}
