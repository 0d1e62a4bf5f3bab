#pragma once
// A sweep grid (configs/sweeps/*.yaml): which sequences, where they come from, the base settings
// and the axes swept over them. Validated on load: unknown keys are InputErrors naming the key.
//
//   sequences: [poster_6dof, boxes_6dof]     # catalog names, or [all]
//   source: sim                              # sim (es-sim twins) | data (ECD layout under data_root)
//   data_root: /path/to/ecd                  # source: data; relative to the grid file
//   sim: {duration_s: 10}
//   base: {accumulator: {...}, vio: {...}}   # over each sequence's sequences.yaml defaults
//   axes: {accumulator.event_window_size: [5000, 10000], accumulator.event_contribution: [0.2, 0.33]}
//   combine: product                         # product | zip
//   metric: mean_position_error_pct          # lower is better; picks each sequence's best run
//   heatmap: [accumulator.event_window_size, accumulator.event_contribution]
#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "es/io/catalog.hpp"

namespace es::sweep {

enum class SequenceSource { sim, data };
enum class Combine { product, zip };

struct Axis {
  std::string key;                  ///< "accumulator.<name>" or "vio.<name>"
  std::vector<YAML::Node> values;   ///< scalars, in the order written
};

struct Grid {
  std::filesystem::path file;
  std::vector<std::string> sequences;
  SequenceSource source = SequenceSource::sim;
  std::filesystem::path data_root;
  double sim_duration_s = 0;        ///< 0: the twin's own duration
  YAML::Node base_accumulator;      ///< map (possibly empty)
  YAML::Node base_vio;
  std::vector<Axis> axes;
  Combine combine = Combine::product;
  std::string metric = "mean_position_error_pct";
  std::vector<std::string> heatmap;  ///< empty or two axis keys
};

/// The estimator setting names a grid may sweep (VioConfig's VINS-Mono names).
const std::vector<std::string>& vio_setting_names();
/// The accumulator setting names a grid may sweep: every key sequences.yaml gives an accumulator.
std::vector<std::string> accumulator_setting_names(const io::Catalog& catalog);

/// Validates `root` as a grid written in `file`. Sequence names must be in the catalog.
Grid parse_grid(const YAML::Node& root, const std::filesystem::path& file, const io::Catalog& catalog);
Grid load_grid(const std::filesystem::path& file, const io::Catalog& catalog);

/// Every combination of axis values, each a list of (key, value) in axis order; one empty
/// combination when there are no axes.
std::vector<std::vector<std::pair<std::string, YAML::Node>>> combinations(const Grid& grid);

}  // namespace es::sweep
