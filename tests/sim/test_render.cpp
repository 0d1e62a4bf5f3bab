#include <gtest/gtest.h>

#include <cmath>

#include "es/io/catalog.hpp"
#include "es/sim/motion.hpp"
#include "es/sim/renderer.hpp"
#include "es/sim/scene.hpp"

namespace {

es::PinholeRadtan davis() { return *es::io::Catalog::load_default().sensor("DAVIS240C").camera; }

// Darkness-weighted centroid of the rendered dot in a window around `guess`.
Eigen::Vector2d dot_centroid(const std::vector<float>& log_image, int width, const Eigen::Vector2d& guess) {
  float background = log_image[static_cast<std::size_t>(std::lround(guess.y()) * width + std::lround(guess.x()) + 8)];
  double sum = 0, sx = 0, sy = 0;
  for (int y = static_cast<int>(guess.y()) - 6; y <= static_cast<int>(guess.y()) + 6; ++y) {
    for (int x = static_cast<int>(guess.x()) - 6; x <= static_cast<int>(guess.x()) + 6; ++x) {
      const double w = std::max(0.0, std::exp(static_cast<double>(background)) -
                                          std::exp(static_cast<double>(log_image[static_cast<std::size_t>(y * width + x)])));
      sum += w;
      sx += w * x;
      sy += w * y;
    }
  }
  return {sx / sum, sy / sum};
}

}  // namespace

TEST(Render, AScenePointAppearsWhereTheCameraModelProjectsIt) {
  const es::PinholeRadtan camera = davis();
  // Dots near the centre and towards the distorted corners; the camera also rolled and moved.
  for (const Eigen::Vector3d& dot : {Eigen::Vector3d(0.05, 1.5, -0.03), Eigen::Vector3d(0.55, 1.5, 0.4), Eigen::Vector3d(-0.45, 1.5, -0.3)}) {
    es::sim::SceneSettings settings;
    settings.type = "dot";
    settings.dot_position = dot;
    settings.dot_radius_m = 0.008;
    settings.texel_m = 0.002;
    const auto built = es::sim::build_scene(settings, 1);
    const es::sim::Renderer renderer(camera, built.scene);
    const Eigen::Vector3d p(0.03, 0.1, -0.02);
    const Eigen::Matrix3d R = es::sim::look_at_rotation(p, Eigen::Vector3d(0.02, 1.5, 0.01)) *
                              Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::vector<float> image;
    renderer.render(R, p, image);
    const Eigen::Vector2d expected = camera.project(R.transpose() * (dot - p));
    ASSERT_TRUE(camera.in_image(expected, 10));
    const Eigen::Vector2d centroid = dot_centroid(image, camera.width, expected);
    EXPECT_LT((centroid - expected).norm(), 0.5) << "dot " << dot.transpose() << " expected " << expected.transpose()
                                                 << " rendered " << centroid.transpose();
  }
}

TEST(Render, TileRenderingEqualsTheFullImage) {
  es::sim::SceneSettings settings;
  settings.type = "boxes";
  const auto built = es::sim::build_scene(settings, 5);
  const es::sim::Renderer renderer(davis(), built.scene);
  const Eigen::Matrix3d R = es::sim::look_at_rotation(built.base_position, built.base_target);
  std::vector<float> full;
  renderer.render(R, built.base_position, full);
  std::vector<float> tile(es::sim::Renderer::kTile * es::sim::Renderer::kTile);
  for (int k = 0; k < renderer.tile_count(); k += 7) {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    renderer.tile_rect(k, x0, y0, x1, y1);
    renderer.render_tile(R, built.base_position, k, tile.data());
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) ASSERT_EQ(tile[static_cast<std::size_t>((y - y0) * (x1 - x0) + x - x0)], full[static_cast<std::size_t>(y * 240 + x)]);
  }
}

// The masks only skip rectangles that cannot be hit: every pixel shades as it does when all the
// rectangles in front of the camera are tried, and a tile mask narrowed by one from the union of
// several poses' bounds (as simulate() narrows per chunk) is the tile mask itself.
TEST(Render, TileMasksSkipOnlyRectanglesThatCannotBeHit) {
  es::sim::SceneSettings settings;
  settings.type = "desk";
  settings.distance_m = 1.2;
  settings.person = true;
  settings.texel_m = 0.004;
  const auto built = es::sim::build_scene(settings, 3);
  const es::sim::Renderer renderer(davis(), built.scene);
  const std::size_t count = built.scene.rects.size();
  std::vector<es::sim::Renderer::Frame> frames(4);
  es::sim::Renderer::RectBounds all;
  all.clear(count);
  for (std::size_t j = 0; j < frames.size(); ++j) {
    const double s = static_cast<double>(j);
    const Eigen::Vector3d p = built.base_position + Eigen::Vector3d(0.05 * s - 0.4, 0.3 - 0.02 * s, -0.2);
    const Eigen::Matrix3d R = es::sim::look_at_rotation(p, built.base_target + Eigen::Vector3d(0.3 * s - 0.6, 0, 0.1 * s - 0.4));
    renderer.prepare(R, p, frames[j], 0.7 * s);
    all.include(frames[j].bounds);
  }
  for (std::size_t k = 0; k < count; ++k) {
    double min_x = INFINITY, max_x = -INFINITY;
    for (const auto& f : frames) min_x = std::min(min_x, f.bounds.min_x[k]), max_x = std::max(max_x, f.bounds.max_x[k]);
    EXPECT_EQ(all.min_x[k], min_x);
    EXPECT_EQ(all.max_x[k], max_x);
  }
  int hits = 0;
  for (const auto& frame : frames) {
    std::uint64_t visible = 0;  // every rectangle with bounds, whatever the tile
    for (std::size_t k = 0; k < count; ++k)
      if (frame.bounds.min_x[k] <= frame.bounds.max_x[k]) visible |= std::uint64_t{1} << k;
    for (int tile = 0; tile < renderer.tile_count(); ++tile) {
      const std::uint64_t mask = renderer.tile_mask(frame, tile);
      ASSERT_EQ(mask & ~visible, 0u);
      ASSERT_EQ(renderer.tile_mask(frame, tile, renderer.tile_mask(all, tile)), mask) << "tile " << tile;
      int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
      renderer.tile_rect(tile, x0, y0, x1, y1);
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          std::uint8_t a = 0, b = 0;
          const float masked = renderer.shade(frame, mask, x, y, a);
          ASSERT_EQ(masked, renderer.shade(frame, visible, x, y, b)) << "pixel " << x << ", " << y;
          ASSERT_EQ(a, b);
          hits += a != es::sim::Renderer::kNoSurface && built.scene.rects[a].body >= 0;
        }
      }
    }
  }
  EXPECT_GT(hits, 1000);  // the person is in view
}

TEST(Render, ShadeSeesTheNearestRectangleAndTheLowerIndexOnATie) {
  // Rectangle 0 and 1 share a plane and a corner (equal t wherever both are hit: 0 must win),
  // rectangle 2 is nearer and covers part of both.
  es::sim::Scene scene;
  auto flat = [&](float value) {
    scene.textures.push_back(es::sim::make_texture(cv::Mat1f(16, 16, value), 0.01));
    return static_cast<int>(scene.textures.size()) - 1;
  };
  auto add = [&](Eigen::Vector3d corner, double extent_u, double extent_v, float value) {
    es::sim::Rect rect;
    rect.corner = corner;
    rect.axis_u = Eigen::Vector3d::UnitX();
    rect.axis_v = Eigen::Vector3d::UnitZ();
    rect.normal = -Eigen::Vector3d::UnitY();
    rect.extent_u = extent_u;
    rect.extent_v = extent_v;
    rect.texture = flat(value);
    scene.rects.push_back(rect);
  };
  add({-1, 2, -1}, 1, 1, 0.0f);
  add({-1, 2, -1}, 2, 2, 1.0f);
  add({-0.2, 1.5, -0.2}, 0.5, 0.5, 2.0f);
  const es::PinholeRadtan camera = davis();
  const es::sim::Renderer renderer(camera, scene);
  const Eigen::Vector3d p = Eigen::Vector3d::Zero();
  const Eigen::Matrix3d R = es::sim::look_at_rotation(p, Eigen::Vector3d(0.1, 2, 0.05));
  es::sim::Renderer::Frame frame;
  renderer.prepare(R, p, frame);
  int counts[3] = {0, 0, 0};
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const Eigen::Vector2d m = camera.pixel_to_normalized(Eigen::Vector2d(x, y));
      const Eigen::Vector3d d = R * Eigen::Vector3d(m.x(), m.y(), 1.0);
      // Where the ray meets each plane, and how far inside the rectangle (negative: outside).
      auto inside = [&](double plane_y, double x0, double z0, double extent) {
        const Eigen::Vector3d q = d * (plane_y / d.y());
        return std::min({q.x() - x0, x0 + extent - q.x(), q.z() - z0, z0 + extent - q.z()});
      };
      const double in2 = inside(1.5, -0.2, -0.2, 0.5), in0 = inside(2, -1, -1, 1), in1 = inside(2, -1, -1, 2);
      if (std::abs(in2) < 1e-3 || std::abs(in0) < 1e-3 || std::abs(in1) < 1e-3) continue;  // too near an edge to tell
      const int expected = in2 > 0 ? 2 : in0 > 0 ? 0 : in1 > 0 ? 1 : es::sim::Renderer::kNoSurface;
      std::uint8_t surface = 0;
      const float value = renderer.shade(frame, renderer.tile_mask(frame, renderer.tile_of(x, y)), x, y, surface);
      ASSERT_EQ(surface, expected) << "pixel " << x << ", " << y;
      if (expected != es::sim::Renderer::kNoSurface) {
        EXPECT_FLOAT_EQ(value, static_cast<float>(expected));
        ++counts[expected];
      }
    }
  }
  for (const int count : counts) EXPECT_GT(count, 500);
}

TEST(Render, ScenesAreSeededAndDeterministic) {
  es::sim::SceneSettings settings;
  settings.type = "poster";
  settings.texel_m = 0.008;
  const auto a = es::sim::build_scene(settings, 9), b = es::sim::build_scene(settings, 9), c = es::sim::build_scene(settings, 10);
  const cv::Mat1f &ta = a.scene.textures[0].levels[0], &tb = b.scene.textures[0].levels[0], &tc = c.scene.textures[0].levels[0];
  EXPECT_EQ(cv::norm(ta, tb, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(ta, tc, cv::NORM_INF), 0.1);
}

TEST(Render, HdrLightSpansThreeOrdersOfMagnitude) {
  es::sim::SceneSettings settings;
  settings.type = "poster";
  settings.hdr = true;
  settings.texel_m = 0.008;
  settings.texture_contrast = 0.0001;  // flat albedo: what remains is the light
  const auto built = es::sim::build_scene(settings, 2);
  double lo = 1e9, hi = -1e9;
  cv::minMaxLoc(built.scene.textures[0].levels[0], &lo, &hi);
  EXPECT_GT(hi - lo, std::log(1000.0) * 0.95);
}
