#pragma once
// One run's settings, typed and resolved before anything runs: which frames, the sensor, the
// accumulator's settings and the estimator's. resolve() does every catalog lookup a run needs
// (sequence entry, sensor, accumulator defaults, estimator block), so es-vio, the benchmarks and
// the sweep (at plan time) all resolve alike, and a bad value is an error before any work.
#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "es/accumulator/settings.hpp"
#include "es/io/catalog.hpp"
#include "es/vio/vio_config.hpp"

namespace es::vio {

enum class FrameKind { events, images };

/// "events" or "images"; anything else is an InputError naming `where`.
FrameKind parse_frame_kind(const std::string& text, const std::string& where);
std::string to_string(FrameKind kind);

struct RunSettings {
  std::string sequence;  ///< the catalog sequence resolved against; empty for data the catalog does not know
  io::SensorInfo sensor;
  FrameKind frames = FrameKind::events;
  accumulator::AccumulatorSettings accumulator;
  VioConfig vio;  ///< camera from the catalog sensor; load_run() puts the sequence's calib.txt over it
  /// What resolve() set otherwise than the catalog says, and why (for the tools to print).
  std::vector<std::string> notes;
};

/// What a caller sets over the catalog: maps of accumulator keys and of estimator keys (VINS names),
/// each with the file its errors name.
struct RunOverrides {
  FrameKind frames = FrameKind::events;
  /// A catalog sensor over the sequence's (data the catalog does not name, e.g. a DAVIS346 bag);
  /// empty: the catalog sequence's sensor, else the DAVIS240C.
  std::string sensor;
  YAML::Node accumulator;
  std::string accumulator_file;
  YAML::Node vio;
  std::string vio_file;
};

/// The overrides of a tool's files: `settings_file` with an accumulator: map, `vio_file` with VINS
/// names (at the top level or under estimator:). Empty paths give no overrides.
RunOverrides overrides_from_files(FrameKind frames, const std::string& settings_file, const std::string& vio_file);

/// The settings of a run of `sequence` (a catalog name; empty or unknown: the catalog's defaults
/// for unknown data on the DAVIS240C) with `overrides` over the catalog's values.
RunSettings resolve(const io::Catalog& catalog, const std::string& sequence, const RunOverrides& overrides);

/// The catalog sequence a directory is named after ("/data/boxes_6dof/" -> boxes_6dof), or "".
std::string sequence_for_directory(const io::Catalog& catalog, const std::filesystem::path& dir);

/// Every resolved setting as a map: what a sweep's manifest records and its run key hashes.
YAML::Node to_yaml(const RunSettings& settings);

}  // namespace es::vio
