// The small tables of an ECD sequence (imu.txt, images.txt, calib.txt) and read_sequence().
#include "es/io/sequence.hpp"

#include "es/core/error.hpp"
#include "es/core/text_file.hpp"
#include "es/core/paths.hpp"
#include "es/io/dataset.hpp"
#include "es/io/tum.hpp"

namespace es::io {
namespace {

void fail_empty(const TextFile& file) { throw InputError(file.path(), "no data lines (the file is empty)"); }

void check_order(const FieldLine& f, Nanoseconds t, bool has_previous, Nanoseconds previous) {
  if (has_previous && t < previous) f.fail(0, "a time not before the previous line's " + format_seconds(previous));
}

ImuSamples imu_table(TextFile& file) {
  static constexpr const char* kNames[] = {"t", "ax", "ay", "az", "gx", "gy", "gz"};
  ImuSamples samples;
  std::string_view line;
  std::size_t number = 0;
  while (file.next(line, number)) {
    FieldLine f(file.path(), number, line, 7, "'t ax ay az gx gy gz'");
    ImuSample s;
    s.t = f.seconds(0, kNames[0]);
    check_order(f, s.t, !samples.empty(), samples.empty() ? 0 : samples.back().t);
    for (int i = 0; i < 3; ++i) s.acc[i] = f.number(1 + i, kNames[1 + i]);
    for (int i = 0; i < 3; ++i) s.gyr[i] = f.number(4 + i, kNames[4 + i]);
    samples.push_back(s);
  }
  if (samples.empty()) fail_empty(file);
  return samples;
}

// Paths as written, relative to the sequence.
std::vector<ImageEntry> images_table(TextFile& file) {
  std::vector<ImageEntry> images;
  std::string_view line;
  std::size_t number = 0;
  while (file.next(line, number)) {
    FieldLine f(file.path(), number, line, 2, "'t images/frame_00000000.png'");
    ImageEntry entry;
    entry.t = f.seconds(0, "t");
    check_order(f, entry.t, !images.empty(), images.empty() ? 0 : images.back().t);
    entry.path = std::string(f.field(1));
    images.push_back(std::move(entry));
  }
  if (images.empty()) fail_empty(file);
  return images;
}

PinholeRadtan calib_table(TextFile& file, int width, int height) {
  std::string_view line;
  std::size_t number = 0;
  if (!file.next(line, number)) fail_empty(file);
  static constexpr const char* kNames[] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
  FieldLine f(file.path(), number, line, 9, "'fx fy cx cy k1 k2 p1 p2 k3'");
  double v[9];
  for (int i = 0; i < 9; ++i) v[i] = f.number(i, kNames[i]);
  if (v[0] <= 0) f.fail(0, "a positive focal length fx");
  if (v[1] <= 0) f.fail(1, "a positive focal length fy");
  if (file.next(line, number)) {
    throw InputError(file.path(), number, std::string(line), "a single calibration line (found a second one)");
  }
  PinholeRadtan camera;
  camera.width = width;
  camera.height = height;
  camera.fx = v[0], camera.fy = v[1], camera.cx = v[2], camera.cy = v[3];
  camera.k1 = v[4], camera.k2 = v[5], camera.p1 = v[6], camera.p2 = v[7], camera.k3 = v[8];
  return camera;
}

}  // namespace

ImuSamples read_imu(const std::filesystem::path& imu_txt) {
  TextFile file(imu_txt.string());
  return imu_table(file);
}

std::vector<ImageEntry> read_images(const std::filesystem::path& images_txt) {
  TextFile file(images_txt.string());
  std::vector<ImageEntry> images = images_table(file);
  const std::filesystem::path dir = std::filesystem::absolute(images_txt).parent_path();
  for (ImageEntry& image : images) image.path = (dir / image.path).lexically_normal();
  return images;
}

PinholeRadtan read_calib(const std::filesystem::path& calib_txt, int width, int height) {
  TextFile file(calib_txt.string());
  return calib_table(file, width, height);
}

ImuSamples parse_imu_text(std::string name, std::string text) {
  TextFile file(std::move(name), std::move(text));
  return imu_table(file);
}

std::vector<ImageEntry> parse_images_text(std::string name, std::string text) {
  TextFile file(std::move(name), std::move(text));
  return images_table(file);
}

PinholeRadtan parse_calib_text(std::string name, std::string text, int width, int height) {
  TextFile file(std::move(name), std::move(text));
  return calib_table(file, width, height);
}

std::filesystem::path event_cache_dir(const ReadOptions& options) {
  if (!options.use_cache) return {};
  return options.cache_dir.empty() ? user_cache_dir() / "events" : options.cache_dir;
}

Sequence read_sequence(const std::filesystem::path& dir, const ReadOptions& options) {
  return read_sequence(*open_dataset(dir, options.topics, options.reader_thread), options);
}

Sequence read_sequence(const Dataset& dataset, const ReadOptions& options) {
  Sequence seq;
  seq.dir = dataset.path();
  seq.width = options.width;
  seq.height = options.height;
  // Returns whether the stream is there; a missing one is noted, and is an error when required.
  auto present = [&](bool has, const std::string& name, bool required) {
    if (has) return true;
    if (required) throw InputError(dataset.where(name), "missing, and it is required here");
    seq.missing_files.push_back(name);
    return false;
  };
  seq.has_events = present(dataset.has_events(), dataset.events_name(), options.require_events);
  if (seq.has_events && options.load_events) {
    seq.events = collect_events(*dataset.events(options.width, options.height, event_cache_dir(options)));
  }
  seq.has_imu = present(dataset.has_imu(), dataset.imu_name(), options.require_imu);
  if (seq.has_imu) seq.imu = dataset.imu();
  seq.has_groundtruth = present(dataset.has_groundtruth(), dataset.groundtruth_name(), options.require_groundtruth);
  if (seq.has_groundtruth) {
    seq.groundtruth = dataset.groundtruth();
    if (seq.groundtruth.empty()) throw InputError(dataset.where(dataset.groundtruth_name()), "no data lines (the file is empty)");
  }
  seq.has_images = present(dataset.has_images(), dataset.images_name(), options.require_images);
  if (seq.has_images) seq.images = dataset.images();
  if (present(dataset.has_calib(), dataset.calib_name(), options.require_calib)) {
    seq.calib = dataset.calib(options.width, options.height);
  }
  return seq;
}

}  // namespace es::io
