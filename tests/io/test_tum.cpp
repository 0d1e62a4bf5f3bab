#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "es/core/error.hpp"
#include "es/io/tum.hpp"

namespace {

std::filesystem::path write_temp(const std::string& name, const std::string& content) {
  const auto path = std::filesystem::temp_directory_path() / ("es_test_tum_" + name);
  std::ofstream(path) << content;
  return path;
}

}  // namespace

TEST(Tum, RoundTripsExactly) {
  es::Trajectory t;
  t.push_back({1468941032275531769LL, {0.1, -2.5, 3.0}, Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5)});
  t.push_back({1468941032305531769LL, {0.2, -2.4, 3.1}, Eigen::Quaterniond::Identity()});
  const auto path = std::filesystem::temp_directory_path() / "es_test_tum_roundtrip.txt";
  es::io::write_tum(path, t);
  const auto back = es::io::read_tum(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].t, t[0].t);
  EXPECT_NEAR(back[0].p.y(), -2.5, 1e-12);
  EXPECT_NEAR(back[0].q.y(), -0.5, 1e-9);
}

TEST(Tum, DecreasingTimeIsAnErrorWithLine) {
  const auto path = write_temp("decreasing.txt", "# c\n2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n");
  try {
    es::io::read_tum(path);
    FAIL();
  } catch (const es::InputError& e) {
    EXPECT_EQ(e.line(), 3u);
  }
}

TEST(Tum, WrongFieldCountAndNonUnitQuaternionAreErrors) {
  EXPECT_THROW(es::io::read_tum(write_temp("short.txt", "1 0 0 0 0 0 1\n")), es::InputError);
  EXPECT_THROW(es::io::read_tum(write_temp("nonunit.txt", "1 0 0 0 0 0 0 2\n")), es::InputError);
  EXPECT_THROW(es::io::read_tum(write_temp("nan.txt", "1 0 0 nan 0 0 0 1\n")), es::InputError);
}
