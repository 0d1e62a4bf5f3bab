#include "es/accumulator/settings.hpp"

#include <cmath>
#include <sstream>

#include "es/core/error.hpp"
#include "es/io/sequence_sensor.hpp"
#include "es/io/yaml.hpp"

namespace es::accumulator {
namespace {

template <typename Enum, std::size_t N>
Enum parse_choice(const std::string& file, const YAML::Node& map, const std::string& key, Enum fallback,
                  const std::pair<const char*, Enum> (&choices)[N]) {
  if (!map[key]) return fallback;
  const std::string text = io::yaml_get<std::string>(file, map, key);
  std::string names;
  for (const auto& [name, value] : choices) {
    if (text == name) return value;
    names += (names.empty() ? "" : " | ") + std::string(name);
  }
  io::yaml_fail(file, map[key], key, "one of " + names);
}

constexpr std::pair<const char*, SliceMethod> kSliceMethods[] = {
    {"number", SliceMethod::number}, {"time", SliceMethod::time}, {"time_and_number", SliceMethod::time_and_number}};
constexpr std::pair<const char*, PolarityMode> kPolarities[] = {{"rectify", PolarityMode::rectify},
                                                                {"keep", PolarityMode::keep}};
constexpr std::pair<const char*, DecayFunction> kDecays[] = {{"none", DecayFunction::none},
                                                             {"step", DecayFunction::step},
                                                             {"linear", DecayFunction::linear},
                                                             {"exponential", DecayFunction::exponential}};

template <typename Enum, std::size_t N>
std::string choice_name(Enum value, const std::pair<const char*, Enum> (&choices)[N]) {
  for (const auto& [name, v] : choices) {
    if (v == value) return name;
  }
  return "?";
}

// A range error names the key; it points at the key's line when the map being applied set it,
// otherwise (a value inherited from the base that clashes with a new one) at the file.
[[noreturn]] void range_fail(const std::string& file, const YAML::Node& map, const std::string& key, double value,
                             const std::string& expected) {
  if (map && map[key]) io::yaml_fail(file, map[key], key, expected);
  std::ostringstream text;
  text << key << " = " << value << ": expected " << expected;
  throw InputError(file, text.str());
}

void validate(const AccumulatorSettings& s, const std::string& file, const YAML::Node& map) {
  if (!std::isfinite(s.frame_rate_hz) || s.frame_rate_hz <= 0 || s.frame_rate_hz > 1e9) {
    range_fail(file, map, "frame_rate_hz", s.frame_rate_hz, "a frame rate in (0, 1e9] Hz");
  }
  if (s.event_window_size < 1) {
    range_fail(file, map, "event_window_size", static_cast<double>(s.event_window_size), "an integer >= 1");
  }
  if (s.no_motion_threshold < 0) {
    range_fail(file, map, "no_motion_threshold", static_cast<double>(s.no_motion_threshold), "an integer >= 0");
  }
  if (!std::isfinite(s.event_contribution) || s.event_contribution <= 0) {
    range_fail(file, map, "event_contribution", s.event_contribution, "a number > 0");
  }
  if (!std::isfinite(s.min_potential)) range_fail(file, map, "min_potential", s.min_potential, "a finite number");
  if (!std::isfinite(s.max_potential) || s.max_potential <= s.min_potential) {
    range_fail(file, map, map["min_potential"] && !map["max_potential"] ? "min_potential" : "max_potential",
               map["min_potential"] && !map["max_potential"] ? s.min_potential : s.max_potential,
               "min_potential < max_potential");
  }
  if (!std::isfinite(s.neutral_potential) || s.neutral_potential < s.min_potential ||
      s.neutral_potential > s.max_potential) {
    range_fail(file, map, "neutral_potential", s.neutral_potential,
               "a neutral_potential in [min_potential, max_potential]");
  }
  const bool decay_uses_param =
      s.decay_function == DecayFunction::linear || s.decay_function == DecayFunction::exponential;
  if (decay_uses_param && (!std::isfinite(s.decay_param) || s.decay_param <= 0)) {
    range_fail(file, map, "decay_param", s.decay_param, "a decay_param > 0 s for linear and exponential decay");
  }
}

}  // namespace

const std::set<std::string>& settings_keys() {
  static const std::set<std::string> keys = {
      "slice_method",    "frame_rate_hz",      "event_window_size", "no_motion_threshold",
      "polarity",        "decay_function",     "decay_param",       "event_contribution",
      "min_potential",   "max_potential",      "neutral_potential"};
  return keys;
}

AccumulatorSettings settings_from_yaml(const YAML::Node& accumulator_map, const std::string& file,
                                       const AccumulatorSettings& base) {
  if (!accumulator_map || accumulator_map.IsNull()) return base;
  io::yaml_check_keys(file, accumulator_map, settings_keys(), "accumulator");
  const YAML::Node& m = accumulator_map;
  AccumulatorSettings s = base;
  s.slice_method = parse_choice(file, m, "slice_method", s.slice_method, kSliceMethods);
  s.frame_rate_hz = io::yaml_get_or<double>(file, m, "frame_rate_hz", s.frame_rate_hz);
  s.event_window_size = io::yaml_get_or<long long>(file, m, "event_window_size", s.event_window_size);
  s.no_motion_threshold = io::yaml_get_or<long long>(file, m, "no_motion_threshold", s.no_motion_threshold);
  s.polarity = parse_choice(file, m, "polarity", s.polarity, kPolarities);
  s.decay_function = parse_choice(file, m, "decay_function", s.decay_function, kDecays);
  s.decay_param = io::yaml_get_or<double>(file, m, "decay_param", s.decay_param);
  s.event_contribution = io::yaml_get_or<double>(file, m, "event_contribution", s.event_contribution);
  s.min_potential = io::yaml_get_or<double>(file, m, "min_potential", s.min_potential);
  s.max_potential = io::yaml_get_or<double>(file, m, "max_potential", s.max_potential);
  s.neutral_potential = io::yaml_get_or<double>(file, m, "neutral_potential", s.neutral_potential);
  validate(s, file, m);
  return s;
}

AccumulatorSettings settings_for_sequence(const io::Catalog& catalog, const std::string& sequence_name) {
  const io::SequenceEntry* entry = catalog.find(sequence_name);
  if (entry == nullptr) {
    throw InputError(catalog.file().string(), "no sequence named '" + sequence_name + "' in the catalog");
  }
  return settings_from_yaml(entry->accumulator, catalog.file().string(), AccumulatorSettings{});
}

AccumulatorSettings settings_for_unknown_sequence(const io::Catalog& catalog) {
  AccumulatorSettings base;
  base.event_contribution = 0.2;
  base.event_window_size = 10000;
  return settings_from_yaml(catalog.root()["accumulator_defaults"], catalog.file().string(), base);
}

AccumulatorSettings settings_for_directory(const io::Catalog& catalog, const std::filesystem::path& sequence_dir) {
  if (const io::SequenceEntry* entry = io::catalog_entry_for(sequence_dir, catalog)) {
    return settings_for_sequence(catalog, entry->name);
  }
  return settings_for_unknown_sequence(catalog);
}

YAML::Node read_settings_file(const std::filesystem::path& path) {
  const std::string file = path.string();
  const YAML::Node root = io::load_yaml_file(path);
  if (!root || root.IsNull()) throw InputError(file, "empty settings file: expected a map with the key 'accumulator'");
  io::yaml_check_keys(file, root, {"accumulator"}, "settings file");
  if (!root["accumulator"]) throw InputError(file, "expected the top-level key 'accumulator'");
  return root["accumulator"];
}

AccumulatorSettings load_settings_file(const std::filesystem::path& path, const AccumulatorSettings& base) {
  return io::yaml_guard(path.string(), [&] { return settings_from_yaml(read_settings_file(path), path.string(), base); });
}

YAML::Node to_yaml(const AccumulatorSettings& s) {
  YAML::Node n;
  n["slice_method"] = to_string(s.slice_method);
  n["frame_rate_hz"] = s.frame_rate_hz;
  n["event_window_size"] = s.event_window_size;
  n["no_motion_threshold"] = s.no_motion_threshold;
  n["polarity"] = to_string(s.polarity);
  n["decay_function"] = to_string(s.decay_function);
  n["decay_param"] = s.decay_param;
  n["event_contribution"] = s.event_contribution;
  n["min_potential"] = s.min_potential;
  n["max_potential"] = s.max_potential;
  n["neutral_potential"] = s.neutral_potential;
  return n;
}

std::string to_string(SliceMethod method) { return choice_name(method, kSliceMethods); }
std::string to_string(PolarityMode polarity) { return choice_name(polarity, kPolarities); }
std::string to_string(DecayFunction decay) { return choice_name(decay, kDecays); }

}  // namespace es::accumulator
