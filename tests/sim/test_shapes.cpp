#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "es/sim/scene.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

// The ink of one shape drawn black on white paper: the texels it fills.
double ink_area(int kind, double radius, double angle) {
  cv::Mat1b image(1400, 1400, static_cast<unsigned char>(255));
  es::sim::draw_ecd_shape(image, kind, cv::Point2d(700.25, 699.5), radius, angle, 0.0, 1.0);
  double ink = 0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) ink += (255.0 - image(y, x)) / 255.0;
  return ink;
}

}  // namespace

// Each shape's area from its geometry (closed forms, in units of radius^2) against the ink the
// rasteriser lays down. The curves are 64- and 48-gons, 0.16 % and 0.19 % short of the curves.
TEST(EcdShapes, InkAreaMatchesTheGeometry) {
  const double root3 = std::sqrt(3.0);
  const double area[es::sim::kEcdShapeKinds] = {
      kPi * 1.0 * 0.6,                                 // ellipse, semi-axes 1 and 0.6
      4.0 * 1.4,                                       // bar
      3 * root3 / 4,                                   // triangle of circumradius 1
      3 * root3 / 4 * (1 - 0.25),                      // its outline: less the triangle of half the size
      3 * root3 / 2 * 0.85 * 0.85,                     // hexagon of circumradius 0.85
      2.5 * 0.85 * 0.85 * std::sin(2 * kPi / 5),       // pentagon of circumradius 0.85
      5 * 0.45 * std::sin(kPi / 5),                    // star: 2n triangles (1, inner, pi / n)
      6 * 0.55 * std::sin(kPi / 6),                    // six-pointed star
      2 * 0.8 * 0.8,                                   // chevron: two parallelograms 0.8 x 0.8
      1.2 * 0.4 + 0.5 * 1.2 * 0.8,                     // arrow: shaft 1.2 x 0.4, head base 1.2 height 0.8
      kPi * 0.8 * 0.8 * (360.0 - 70.0) / 360.0,        // disc less a 70-degree wedge
      kPi * 0.85 * 0.85,                               // circle
  };
  const double r = 150.0;
  for (int kind = 0; kind < es::sim::kEcdShapeKinds; ++kind) {
    for (const double angle : {0.0, 0.7}) {
      const double measured = (ink_area(kind, 2 * r, angle) - 2 * ink_area(kind, r, angle)) / (2 * r * r);
      EXPECT_NEAR(measured / area[kind], 1.0, 0.01) << "kind " << kind << " angle " << angle;
    }
  }
}

TEST(EcdShapes, GreyAndPaperAreTheLevelsDrawn) {
  cv::Mat1b image(200, 200, static_cast<unsigned char>(200));
  // The outlined triangle: ink between the two triangles, paper inside the inner one.
  es::sim::draw_ecd_shape(image, 3, cv::Point2d(100, 100), 80.0, 0.0, 0.4, 0.8);
  // The first corner is straight up (-y): the outer triangle's base is 40 below the centre, the inner's 20.
  EXPECT_EQ(image(100 + 30, 100), cv::saturate_cast<unsigned char>(0.4 * 255));  // below the centre: the ink band
  EXPECT_EQ(image(100, 100), cv::saturate_cast<unsigned char>(0.8 * 255));       // the centre: paper
  EXPECT_EQ(image(5, 5), 200);                                                   // outside: untouched
}

TEST(EcdShapes, AnUnknownKindIsRefused) {
  cv::Mat1b image(10, 10, static_cast<unsigned char>(255));
  EXPECT_THROW(es::sim::draw_ecd_shape(image, es::sim::kEcdShapeKinds, cv::Point2d(5, 5), 3, 0, 0, 1), std::invalid_argument);
}
