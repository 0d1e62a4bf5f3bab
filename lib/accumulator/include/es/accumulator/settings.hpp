#pragma once
// Accumulator settings: how events become frames. Flat keys under `accumulator:` so that a sweep
// can name any of them; defaults come from sequences.yaml, a settings file overrides them.
#include <filesystem>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "es/io/catalog.hpp"

namespace es::accumulator {

enum class SliceMethod { number, time, time_and_number };
enum class PolarityMode { rectify, keep };
enum class DecayFunction { none, step, linear, exponential };

struct AccumulatorSettings {
  SliceMethod slice_method = SliceMethod::time_and_number;
  double frame_rate_hz = 30;         ///< frame times for time and time_and_number
  long long event_window_size = 10000;  ///< N for number and time_and_number
  long long no_motion_threshold = 0;    ///< events per frame interval below which a frame repeats; 0: off
  PolarityMode polarity = PolarityMode::rectify;
  DecayFunction decay_function = DecayFunction::step;
  /// Seconds. linear: time for a pixel as far from neutral as [min, max] allows to reach neutral;
  /// exponential: time constant. Unused by none and step.
  double decay_param = 0.1;
  double event_contribution = 0.2;
  double min_potential = 0.0;
  double max_potential = 1.0;
  double neutral_potential = 0.0;
};

/// The keys `accumulator:` accepts.
const std::set<std::string>& settings_keys();

/// Applies the keys of `accumulator_map` over `base` and validates the result. Unknown keys, values
/// of the wrong type and out-of-range values are InputErrors naming `file` and the key.
AccumulatorSettings settings_from_yaml(const YAML::Node& accumulator_map, const std::string& file,
                                       const AccumulatorSettings& base);

/// The settings of a catalog sequence (accumulator_defaults with its own keys merged, as the catalog
/// holds them). Throws InputError if the sequence is not in the catalog.
AccumulatorSettings settings_for_sequence(const io::Catalog& catalog, const std::string& sequence_name);

/// Settings for data that is not a catalog sequence: accumulator_defaults plus event_contribution 0.2
/// and event_window_size 10000 (the most common Table 2 values).
AccumulatorSettings settings_for_unknown_sequence(const io::Catalog& catalog);

/// settings_for_sequence when the directory's basename names a catalog sequence, else
/// settings_for_unknown_sequence.
AccumulatorSettings settings_for_directory(const io::Catalog& catalog, const std::filesystem::path& sequence_dir);

/// The accumulator: map of a settings file whose top-level key is `accumulator:` (any other
/// top-level key is an error).
YAML::Node read_settings_file(const std::filesystem::path& path);

/// Loads a settings file whose top-level key is `accumulator:` and applies it over `base`.
/// Any other top-level key is an error (a typo would otherwise be ignored).
AccumulatorSettings load_settings_file(const std::filesystem::path& path, const AccumulatorSettings& base);

/// All keys, resolved, as a map a sweep records (and settings_from_yaml reads back identically).
YAML::Node to_yaml(const AccumulatorSettings& settings);

std::string to_string(SliceMethod method);
std::string to_string(PolarityMode polarity);
std::string to_string(DecayFunction decay);

}  // namespace es::accumulator
