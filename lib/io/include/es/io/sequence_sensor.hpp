#pragma once
// Which sensor recorded a sequence directory: tools name a directory, sequences.yaml knows the
// sensor of every ECD sequence by name, and flags may say otherwise.
#include <filesystem>
#include <optional>

#include "es/core/camera.hpp"
#include "es/io/catalog.hpp"

namespace es::io {

struct SensorSize {
  int width = 240;  ///< DAVIS240C, the sensor of every ECD sequence
  int height = 180;
  BagTopics topics;  ///< the catalog sensor's bag topics, else the ECD's
};

/// The catalog entry whose name is the directory's name ("/data/boxes_6dof/" -> boxes_6dof; a zip or
/// bag without its extension: "/data/boxes_6dof.bag" -> boxes_6dof), if any.
const SequenceEntry* catalog_entry_for(const std::filesystem::path& seq_dir, const Catalog& catalog);

/// The sensor size of a sequence: each given flag wins; else the catalog sensor of the directory's
/// sequence; else 240x180. Throws InputError for a non-positive flag.
SensorSize sensor_size_for(const std::filesystem::path& seq_dir, const Catalog& catalog,
                           std::optional<int> width_flag = std::nullopt, std::optional<int> height_flag = std::nullopt);

/// The camera of a sequence: its calib.txt (a bag's camera_info) when present (read strictly), else the calibration of the
/// directory's catalog sensor, else nullopt. `size` sets the image size of the result.
std::optional<PinholeRadtan> camera_for(const std::filesystem::path& seq_dir, const Catalog& catalog, SensorSize size);

}  // namespace es::io
