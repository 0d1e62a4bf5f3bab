#include "es/io/sequence_sensor.hpp"

#include "es/core/error.hpp"
#include "es/io/dataset.hpp"
#include "es/io/sequence.hpp"

namespace es::io {

const SequenceEntry* catalog_entry_for(const std::filesystem::path& seq_dir, const Catalog& catalog) {
  std::filesystem::path normal = seq_dir.lexically_normal();
  if (normal.filename().empty()) normal = normal.parent_path();  // "dir/" names "dir"
  if (normal.filename() == "." || normal.filename().empty()) normal = std::filesystem::absolute(normal).lexically_normal();
  if (normal.filename().empty()) normal = normal.parent_path();
  if (normal.extension() == ".zip" || normal.extension() == ".bag") normal.replace_extension();
  return catalog.find(normal.filename().string());
}

SensorSize sensor_size_for(const std::filesystem::path& seq_dir, const Catalog& catalog, std::optional<int> width_flag,
                           std::optional<int> height_flag) {
  SensorSize size;
  if (const SequenceEntry* entry = catalog_entry_for(seq_dir, catalog)) {
    const SensorInfo& sensor = catalog.sensor(entry->sensor);
    size.width = sensor.width;
    size.height = sensor.height;
    size.topics = sensor.topics;
  }
  auto check = [](std::optional<int> flag, const char* name) {
    if (flag && (*flag <= 0 || *flag > 65535)) {
      throw InputError(std::string("--") + name, std::string("expected a sensor ") + name + " in [1, 65535], got " + std::to_string(*flag));
    }
  };
  check(width_flag, "width");
  check(height_flag, "height");
  if (width_flag) size.width = *width_flag;
  if (height_flag) size.height = *height_flag;
  return size;
}

std::optional<PinholeRadtan> camera_for(const std::filesystem::path& seq_dir, const Catalog& catalog, SensorSize size) {
  if (std::filesystem::is_directory(seq_dir)) {
    const std::filesystem::path calib_txt = seq_dir / "calib.txt";
    if (std::filesystem::exists(calib_txt)) return read_calib(calib_txt, size.width, size.height);
  } else {
    const std::unique_ptr<Dataset> dataset = open_dataset(seq_dir, size.topics);
    if (dataset->has_calib()) return dataset->calib(size.width, size.height);
  }
  const SequenceEntry* entry = catalog_entry_for(seq_dir, catalog);
  if (entry == nullptr) return std::nullopt;
  std::optional<PinholeRadtan> camera = catalog.sensor(entry->sensor).camera;
  if (camera) {
    camera->width = size.width;
    camera->height = size.height;
  }
  return camera;
}

}  // namespace es::io
