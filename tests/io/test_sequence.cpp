// Writers then readers give back the same data exactly; every bad table is an InputError.
#include <map>
#include <random>

#include "es/io/sequence.hpp"
#include "es/io/tum.hpp"
#include "test_io_fixture.hpp"

namespace es::io {
namespace {

using testing::expect_input_error;
using SequenceIo = testing::ScratchDir;

ReadOptions no_cache() {
  ReadOptions options;
  options.use_cache = false;
  return options;
}

Events random_events(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Events events;
  Nanoseconds t = 1468941032275531768;
  for (std::size_t i = 0; i < n; ++i) {
    t += static_cast<Nanoseconds>(rng() % 5000);
    events.push_back({t, static_cast<std::uint16_t>(rng() % 240), static_cast<std::uint16_t>(rng() % 180),
                      static_cast<std::uint8_t>(rng() % 2)});
  }
  return events;
}

TEST_F(SequenceIo, WritersRoundTripExactly) {
  const Events events = random_events(3000, 1);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> normal(0.0, 3.0);
  ImuSamples imu;
  for (int i = 0; i < 500; ++i) {
    imu.push_back({1000000 * static_cast<Nanoseconds>(i) + 17, Eigen::Vector3d(normal(rng), normal(rng), 9.81 + normal(rng)),
                   Eigen::Vector3d(normal(rng), normal(rng), 1e-300 * normal(rng))});
  }
  std::vector<ImageEntry> images;
  for (int i = 0; i < 10; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "images/frame_%08d.png", i);
    images.push_back({41666667 * static_cast<Nanoseconds>(i), (dir() / name).lexically_normal()});
  }
  PinholeRadtan camera;
  camera.fx = 200.9354865692783, camera.fy = 200.89946616435034, camera.cx = 133.58676606909603;
  camera.cy = 112.08505671136956, camera.k1 = -0.38640748987579837, camera.k2 = 0.20391235914789577;
  camera.p1 = 0.0012730390721902355, camera.p2 = -0.00032779390763385696, camera.k3 = 0.0;
  Trajectory groundtruth = {{5, Eigen::Vector3d(1, 2, 3), Eigen::Quaterniond(1, 0, 0, 0)}};

  write_events(dir() / "events.txt", events);
  write_imu(dir() / "imu.txt", imu);
  write_images_txt(dir() / "images.txt", images, dir());
  write_calib(dir() / "calib.txt", camera);
  write_tum(dir() / "groundtruth.txt", groundtruth);

  const Sequence seq = read_sequence(dir(), no_cache());
  EXPECT_TRUE(seq.has_events && seq.has_imu && seq.has_groundtruth && seq.has_images && seq.calib);
  EXPECT_TRUE(seq.missing_files.empty());
  ASSERT_EQ(seq.events.size(), events.size());
  for (std::size_t i = 0; i < events.size(); ++i) {
    ASSERT_EQ(seq.events[i].t, events[i].t);
    ASSERT_EQ(seq.events[i].x, events[i].x);
    ASSERT_EQ(seq.events[i].y, events[i].y);
    ASSERT_EQ(seq.events[i].polarity, events[i].polarity);
  }
  ASSERT_EQ(seq.imu.size(), imu.size());
  for (std::size_t i = 0; i < imu.size(); ++i) {
    ASSERT_EQ(seq.imu[i].t, imu[i].t);
    ASSERT_EQ(seq.imu[i].acc, imu[i].acc);  // bit-exact: shortest round-trip formatting
    ASSERT_EQ(seq.imu[i].gyr, imu[i].gyr);
  }
  ASSERT_EQ(seq.images.size(), images.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    EXPECT_EQ(seq.images[i].t, images[i].t);
    EXPECT_EQ(seq.images[i].path, images[i].path);
  }
  EXPECT_EQ(seq.calib->fx, camera.fx);
  EXPECT_EQ(seq.calib->cy, camera.cy);
  EXPECT_EQ(seq.calib->k1, camera.k1);
  EXPECT_EQ(seq.calib->p2, camera.p2);
  EXPECT_EQ(seq.calib->width, 240);
  ASSERT_EQ(seq.groundtruth.size(), 1u);
  EXPECT_EQ(seq.groundtruth[0].t, 5);
}

TEST_F(SequenceIo, EventsAcrossReadBlocks) {
  // More than one 8 MB read block: lines cross block ends, line numbers run on across them.
  const Events events = random_events(400'000, 5);
  write_events(dir() / "events.txt", events);
  const Events read = read_events(dir() / "events.txt", no_cache());
  ASSERT_EQ(read.size(), events.size());
  for (std::size_t i = 0; i < events.size(); ++i) {
    ASSERT_EQ(read[i].t, events[i].t) << i;
    ASSERT_EQ(read[i].x, events[i].x) << i;
  }
  std::ofstream(dir() / "events.txt", std::ios::app) << format_seconds(events.back().t) << " 1 2 3\n";
  expect_input_error([&] { read_events(dir() / "events.txt", no_cache()); }, events.size() + 1, "polarity 0 or 1");
  std::ofstream(dir() / "events.txt", std::ios::trunc) << "0.1 1 2 1\n0.2 3";
  expect_input_error([&] { read_events(dir() / "events.txt", no_cache()); }, 2, "truncated");
  expect_input_error([&] { read_events(dir(), no_cache()); }, 0, "not a regular file");
}

TEST_F(SequenceIo, ImagesTxtIsRelativeToTheSequence) {
  write_images_txt(dir() / "images.txt", {{0, dir() / "images" / "frame_00000000.png"}}, dir());
  std::ifstream in(dir() / "images.txt");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "0.000000000 images/frame_00000000.png");
}

TEST_F(SequenceIo, MissingFilesAreReportedAndErrorsOnlyWhenRequired) {
  write("events.txt", "0.1 1 2 1\n");
  const Sequence seq = read_sequence(dir(), no_cache());
  EXPECT_TRUE(seq.has_events);
  EXPECT_FALSE(seq.has_imu);
  EXPECT_FALSE(seq.has_groundtruth);
  EXPECT_EQ(seq.missing_files, (std::vector<std::string>{"imu.txt", "groundtruth.txt", "images.txt", "calib.txt"}));
  ReadOptions options = no_cache();
  options.require_imu = true;
  expect_input_error([&] { read_sequence(dir(), options); }, 0, "imu.txt: missing");
  options = no_cache();
  options.require_groundtruth = true;
  expect_input_error([&] { read_sequence(dir(), options); }, 0, "groundtruth.txt: missing");
  expect_input_error([&] { read_sequence(dir() / "nope", no_cache()); }, 0, "not a sequence directory");
}

TEST_F(SequenceIo, MissingEventsFile) {
  expect_input_error([&] { read_events(dir() / "events.txt", no_cache()); }, 0, "cannot open");
  expect_input_error([&] { read_events(dir() / "events.txt", ReadOptions{}); }, 0, "cannot open");
  ReadOptions options = no_cache();
  options.require_events = true;
  expect_input_error([&] { read_sequence(dir(), options); }, 0, "events.txt: missing");
}

TEST_F(SequenceIo, EventsCheckedAgainstTheSensorSizeOfTheOptions) {
  write("events.txt", "0.1 300 200 1\n");
  expect_input_error([&] { read_sequence(dir(), no_cache()); }, 1, "[0, 240)");
  ReadOptions options = no_cache();
  options.width = 346;
  options.height = 260;
  EXPECT_EQ(read_sequence(dir(), options).events.size(), 1u);
  options.width = 0;
  expect_input_error([&] { read_sequence(dir(), options); }, 0, "sensor size");
}

TEST_F(SequenceIo, BadEventsThroughReadSequence) {
  write("events.txt", "0.1 1 2 1\n0.05 1 2 1\n");
  expect_input_error([&] { read_sequence(dir(), no_cache()); }, 2, "not before");
  write("events.txt", "");
  expect_input_error([&] { read_sequence(dir(), no_cache()); }, 0, "no events");
}

TEST_F(SequenceIo, BadImu) {
  const std::string good = "0.001 0.1 0.2 9.8 0.01 0.02 0.03\n";
  auto read = [&](const std::string& content) {
    write("imu.txt", content);
    read_sequence(dir(), no_cache());
  };
  expect_input_error([&] { read(good + "0.002 0.1 0.2 9.8 0.01 0.02\n"); }, 2, "7 fields");
  expect_input_error([&] { read(good + "0.002 0.1 0.2 nan? 0.01 0.02 0.03\n"); }, 2, "number for 'az'");
  expect_input_error([&] { read(good + "0.002 0.1 0.2 9.8 0.01 0.02 0.03x\n"); }, 2, "number for 'gz'");
  expect_input_error([&] { read(good + "0.0005 0.1 0.2 9.8 0.01 0.02 0.03\n"); }, 2, "not before");
  expect_input_error([&] { read(good + "0.002 0.1 0.2"); }, 2, "7 fields");
  expect_input_error([&] { read(""); }, 0, "empty");
}

TEST_F(SequenceIo, BadGroundtruth) {
  const std::string good = "0.005 1 2 3 0 0 0 1\n";
  auto read = [&](const std::string& content) {
    write("groundtruth.txt", content);
    read_sequence(dir(), no_cache());
  };
  expect_input_error([&] { read(good + "0.010 1 2 3 0 0 0\n"); }, 2, "8 fields");
  expect_input_error([&] { read(good + "0.010 1 two 3 0 0 0 1\n"); }, 2, "number for 'py'");
  expect_input_error([&] { read(good + "0.001 1 2 3 0 0 0 1\n"); }, 2, "not before");
  expect_input_error([&] { read(good + "0.010 1 2"); }, 2, "8 fields");
  expect_input_error([&] { read(""); }, 0, "empty");
}

TEST_F(SequenceIo, BadImages) {
  const std::string good = "0.0 images/frame_00000000.png\n";
  auto read = [&](const std::string& content) {
    write("images.txt", content);
    read_sequence(dir(), no_cache());
  };
  expect_input_error([&] { read(good + "0.04\n"); }, 2, "2 fields");
  expect_input_error([&] { read(good + "zero images/frame_00000001.png\n"); }, 2, "decimal time");
  expect_input_error([&] { read("0.5 a.png\n0.4 b.png\n"); }, 2, "not before");
  expect_input_error([&] { read(""); }, 0, "empty");
}

TEST_F(SequenceIo, BadCalib) {
  auto read = [&](const std::string& content) {
    write("calib.txt", content);
    read_sequence(dir(), no_cache());
  };
  expect_input_error([&] { read("200 200 120 90 0 0 0 0\n"); }, 1, "9 fields");
  expect_input_error([&] { read("200 200 120 90 0 0 0 0 k3\n"); }, 1, "number for 'k3'");
  expect_input_error([&] { read("-200 200 120 90 0 0 0 0 0\n"); }, 1, "positive focal length fx");
  expect_input_error([&] { read("200 200 120 90 0 0 0 0 0\n200 200 120 90 0 0 0 0 0\n"); }, 2, "single calibration line");
  expect_input_error([&] { read(""); }, 0, "empty");
}

}  // namespace
}  // namespace es::io

namespace es::io {
namespace {

TEST_F(SequenceIo, CrlfLineEndingsReadLikeLf) {
  // Public copies of ECD files carry Windows line endings: every table reads the same with them.
  const std::map<std::string, std::string> files = {
      {"events.txt", "1468941032.275531768 1 2 1\n1468941032.275532768 239 179 0\n1468941032.2755338 5 6 1\n"},
      {"imu.txt", "1468941032.2755 0.1 -9.8 0.2 0.01 0.02 -0.03\n1468941032.2765 0.1 -9.8 0.2 0.01 0.02 -0.03\n"},
      {"groundtruth.txt", "# t px py pz qx qy qz qw\n1468941032.2755 1 2 3 0 0 0 1\n"},
      {"images.txt", "1468941032.2755 images/frame_00000000.png\n"},
      {"calib.txt", "200 201 120 90 -0.3 0.1 0.001 -0.002 0\n"}};
  for (const auto& [name, text] : files) {
    write("lf/" + name, text);
    std::string crlf;
    for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    write("crlf/" + name, crlf);
  }
  const Sequence lf = read_sequence(dir() / "lf", no_cache());
  const Sequence crlf = read_sequence(dir() / "crlf", no_cache());
  ASSERT_EQ(crlf.events.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(crlf.events[i].t, lf.events[i].t);
    EXPECT_EQ(crlf.events[i].x, lf.events[i].x);
    EXPECT_EQ(crlf.events[i].polarity, lf.events[i].polarity);
  }
  EXPECT_EQ(crlf.events[2].t, 1468941032275533800);
  ASSERT_EQ(crlf.imu.size(), 2u);
  EXPECT_EQ(crlf.imu[1].gyr, lf.imu[1].gyr);
  ASSERT_EQ(crlf.groundtruth.size(), 1u);
  EXPECT_EQ(crlf.groundtruth[0].p, lf.groundtruth[0].p);
  ASSERT_EQ(crlf.images.size(), 1u);
  EXPECT_EQ(crlf.images[0].path, dir() / "crlf" / "images" / "frame_00000000.png");
  EXPECT_EQ(crlf.calib->k3, lf.calib->k3);
}

}  // namespace
}  // namespace es::io
