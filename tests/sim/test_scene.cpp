#include <gtest/gtest.h>

#include <cmath>

#include "es/sim/scene.hpp"

namespace {

// 128 + a sin(2 pi x / 4) (128, 128 + a, 128, 128 - a: whole grey levels): a period of 4 texels,
// which a Gaussian blur of 4 texels takes down by exp(-2 pi^2 sigma^2 / period^2) = exp(-2 pi^2)
// ~ 3e-9, so its fine detail is the whole sinusoid (sd a / sqrt 2). Returns the sd about the mean (computed here, by a loop) of the equalized image.
double equalized_sd(double amplitude, double target, double& mean) {
  constexpr double kPi = 3.14159265358979323846;
  cv::Mat1b image(40, 200);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) image(y, x) = cv::saturate_cast<unsigned char>(128 + amplitude * std::sin(2 * kPi * x / 4));
  es::sim::equalize_print_detail(image, target, 4.0);
  double sum = 0, squares = 0;
  const double n = static_cast<double>(image.total());
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) sum += image(y, x);
  mean = sum / n;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) squares += (image(y, x) - mean) * (image(y, x) - mean);
  return std::sqrt(squares / n);
}

}  // namespace

TEST(PrintDetail, FineDetailIsBroughtToTheTarget) {
  double mean = 0;
  // sd 14.1 -> 30 (gain 2.12) and 70.7 -> 30 (gain 0.42); rounding the amplitude to whole grey
  // levels moves the sd by at most 0.5 / sqrt 2 = 0.354.
  EXPECT_NEAR(equalized_sd(20, 30, mean), 30.0, 0.36);
  EXPECT_NEAR(mean, 128, 0.5);
  EXPECT_NEAR(equalized_sd(100, 30, mean), 30.0, 0.36);
  EXPECT_NEAR(mean, 128, 0.5);
}

TEST(PrintDetail, TheGainIsHeldToItsBounds) {
  double mean = 0;
  // sd 2.83 would need a gain of 10.6: held to 2.5, the amplitude 10 exactly (sd 7.07).
  EXPECT_NEAR(equalized_sd(4, 30, mean), 2.5 * 4 / std::sqrt(2.0), 1e-9);
  // A flat print has no detail to scale and stays as it was.
  cv::Mat1b flat(20, 20, static_cast<unsigned char>(77));
  es::sim::equalize_print_detail(flat, 30, 4.0);
  EXPECT_EQ(cv::countNonZero(flat != 77), 0);
}
