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
//   draws: 5                                 # runs per cell, each with the frame clock moved (default 1)
//   draw_seed: 0                             # 0: offsets k/N of a frame period; else seeded uniform ones
//   race: false                              # true (per sequence) | pooled | false: F-Race over the draws
//   fake: {noise: 0.1, common_noise: 0.05}   # only the fake runner reads it (tests of the statistics)
//
// A draw. One run of es-vio is one draw of a chaotic process: a 1 % nudge of a setting moves its
// error by about 2x. A draw is the same run with the start of the frame clock (t_0 = first event
// + offset) moved within one frame period; with slicing by number the first window starts at the
// first event at or after t_0, so it moves alike. No setting fixes that offset (the recording
// starts when it starts), so no draw is privileged, and every cell of a sequence runs the same
// offsets, so cells are compared on common draws (a paired design). Seed 0 takes the offsets
// k/N of a period (k = 0..N-1, so draw 0 is the run of a grid without draws); another seed takes
// N offsets uniform in [0, 1) of a period from std::mt19937_64(seed). On rendered images, which
// have no frame clock of es's own, draw k starts the estimator at image k (es/vio/draws.hpp).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "es/io/catalog.hpp"
#include "es/vio/draws.hpp"

namespace es::sweep {

enum class SequenceSource { sim, data };
enum class Combine { product, zip };
/// off: every cell runs every draw. per_sequence: F-Race within each sequence. pooled: one race
/// over all sequences, with (sequence, draw) as blocks.
enum class RaceMode { off, per_sequence, pooled };

/// What the fake runner adds to its closed-form score: a log-normal factor exp(noise * z) with
/// z ~ N(0, 1) per (sequence, cell, draw), and exp(common_noise * z') per (sequence, draw),
/// shared by every cell (what pairing on common draws removes).
struct FakeNoise {
  double noise = 0;
  double common_noise = 0;
};

/// The smallest number of draws before a race drops a cell (F-Race's usual first test).
inline constexpr std::size_t kRaceMinimumDraws = 3;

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
  std::size_t draws = 1;
  std::uint64_t draw_seed = 0;
  RaceMode race = RaceMode::off;
  std::optional<FakeNoise> fake;
};

/// "off", "per_sequence" or "pooled" (what manifests record); parse_race_mode also takes the
/// grid's spellings true/false.
std::string to_string(RaceMode mode);
RaceMode parse_race_mode(const std::string& text, const std::string& where);

/// The draws' offsets as fractions of a frame period (es/vio/draws.hpp: es-vio --draw shares them).
using vio::draw_fractions;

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
