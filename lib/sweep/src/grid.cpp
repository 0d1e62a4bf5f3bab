#include "es/sweep/grid.hpp"


#include <algorithm>
#include <random>
#include <set>

#include "es/core/error.hpp"
#include "es/io/yaml.hpp"
#include "es/vio/vio_config.hpp"

namespace es::sweep {
namespace {

std::size_t line_of(const YAML::Node& node) { return node ? static_cast<std::size_t>(node.Mark().line + 1) : 0; }

YAML::Node section_map(const std::string& file, const YAML::Node& parent, const std::string& key) {
  const YAML::Node node = parent[key];
  if (!node || node.IsNull()) return YAML::Node(YAML::NodeType::Map);
  if (!node.IsMap()) io::yaml_fail(file, node, key, "a map");
  return node;
}

void check_setting(const std::string& file, const YAML::Node& where, const std::string& section,
                   const std::string& name, const std::vector<std::string>& allowed) {
  if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) return;
  std::string list;
  for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
  throw InputError(file, line_of(where), section + "." + name, "a known " + section + " setting (" + list + ")");
}

void check_settings_map(const std::string& file, const YAML::Node& map, const std::string& section,
                        const std::vector<std::string>& allowed) {
  for (const auto& entry : map) {
    check_setting(file, entry.first, section, entry.first.as<std::string>(), allowed);
    if (!entry.second.IsScalar()) io::yaml_fail(file, entry.second, entry.first.as<std::string>(), "a scalar value");
  }
}

}  // namespace

const std::vector<std::string>& vio_setting_names() {
  // The estimator's own list, so a grid accepts exactly what make_vio_config does.
  static const std::vector<std::string> names(vio::vio_setting_keys().begin(), vio::vio_setting_keys().end());
  return names;
}

std::vector<std::string> accumulator_setting_names(const io::Catalog& catalog) {
  std::set<std::string> names;
  for (const auto& entry : catalog.root()["accumulator_defaults"]) names.insert(entry.first.as<std::string>());
  for (const auto& sequence : catalog.sequences()) {
    for (const auto& entry : sequence.accumulator) names.insert(entry.first.as<std::string>());
  }
  return {names.begin(), names.end()};
}

Grid parse_grid(const YAML::Node& root, const std::filesystem::path& file, const io::Catalog& catalog) {
  const std::string f = file.string();
  if (!root || !root.IsMap()) throw InputError(f, "expected a grid: a YAML map with sequences and axes");
  io::yaml_check_keys(f, root, {"sequences", "source", "data_root", "sim", "base", "axes", "combine", "metric", "heatmap", "draws",
                       "draw_seed", "race", "fake"},
                      "grid");
  Grid grid;
  grid.file = file;

  const YAML::Node sequences = root["sequences"];
  if (!sequences || !sequences.IsSequence() || sequences.size() == 0) {
    io::yaml_fail(f, sequences ? sequences : root, "sequences", "a non-empty list of sequence names");
  }
  for (const auto& node : sequences) {
    const std::string name = node.as<std::string>();
    if (name == "all") {
      for (const auto& s : catalog.sequences()) grid.sequences.push_back(s.name);
      continue;
    }
    if (catalog.find(name) == nullptr) {
      throw InputError(f, line_of(node), name, "a sequence of " + catalog.file().string() + " (or 'all')");
    }
    grid.sequences.push_back(name);
  }

  const std::string source = io::yaml_get_or<std::string>(f, root, "source", "sim");
  if (source == "sim") {
    grid.source = SequenceSource::sim;
  } else if (source == "data") {
    grid.source = SequenceSource::data;
    const std::filesystem::path data_root = io::yaml_get<std::string>(f, root, "data_root");
    grid.data_root = data_root.is_absolute() ? data_root : std::filesystem::absolute(file).parent_path() / data_root;
  } else {
    io::yaml_fail(f, root["source"], "source", "sim or data");
  }

  const YAML::Node sim = section_map(f, root, "sim");
  io::yaml_check_keys(f, sim, {"duration_s"}, "sim");
  grid.sim_duration_s = io::yaml_get_or<double>(f, sim, "duration_s", 0.0);
  if (grid.sim_duration_s < 0) io::yaml_fail(f, sim["duration_s"], "duration_s", "a duration >= 0 s");

  const YAML::Node base = section_map(f, root, "base");
  io::yaml_check_keys(f, base, {"accumulator", "vio"}, "base");
  const std::vector<std::string> accumulator_names = accumulator_setting_names(catalog);
  grid.base_accumulator = YAML::Clone(section_map(f, base, "accumulator"));
  grid.base_vio = YAML::Clone(section_map(f, base, "vio"));
  check_settings_map(f, grid.base_accumulator, "accumulator", accumulator_names);
  check_settings_map(f, grid.base_vio, "vio", vio_setting_names());

  for (const auto& entry : section_map(f, root, "axes")) {
    Axis axis;
    axis.key = entry.first.as<std::string>();
    const auto dot = axis.key.find('.');
    const std::string section = axis.key.substr(0, dot);
    if (dot == std::string::npos || (section != "accumulator" && section != "vio")) {
      throw InputError(f, line_of(entry.first), axis.key, "an axis key 'accumulator.<setting>' or 'vio.<setting>'");
    }
    check_setting(f, entry.first, section, axis.key.substr(dot + 1),
                  section == "accumulator" ? accumulator_names : vio_setting_names());
    if (!entry.second.IsSequence() || entry.second.size() == 0) {
      io::yaml_fail(f, entry.second, axis.key, "a non-empty list of values");
    }
    for (const auto& value : entry.second) {
      if (!value.IsScalar()) io::yaml_fail(f, value, axis.key, "scalar values");
      axis.values.push_back(value);  // not a clone: the node keeps its line for plan-time errors
    }
    grid.axes.push_back(std::move(axis));
  }

  const std::string combine = io::yaml_get_or<std::string>(f, root, "combine", "product");
  if (combine == "zip") {
    grid.combine = Combine::zip;
    for (const auto& axis : grid.axes) {
      if (axis.values.size() != grid.axes.front().values.size()) {
        io::yaml_fail(f, root["axes"][axis.key], axis.key, "as many values as every other axis (combine: zip)");
      }
    }
  } else if (combine != "product") {
    io::yaml_fail(f, root["combine"], "combine", "product or zip");
  }

  grid.metric = io::yaml_get_or<std::string>(f, root, "metric", grid.metric);
  if (const YAML::Node heatmap = root["heatmap"]) {
    if (!heatmap.IsSequence() || heatmap.size() != 2) io::yaml_fail(f, heatmap, "heatmap", "a list of two axis keys");
    for (const auto& key : heatmap) {
      const std::string k = key.as<std::string>();
      const bool known = std::any_of(grid.axes.begin(), grid.axes.end(), [&](const Axis& a) { return a.key == k; });
      if (!known) throw InputError(f, line_of(key), k, "a key of 'axes'");
      grid.heatmap.push_back(k);
    }
  }

  const std::int64_t draws = io::yaml_get_or<std::int64_t>(f, root, "draws", 1);
  if (draws < 1 || draws > 10000) io::yaml_fail(f, root["draws"], "draws", "a number of draws from 1 to 10000");
  grid.draws = static_cast<std::size_t>(draws);
  const std::int64_t seed = io::yaml_get_or<std::int64_t>(f, root, "draw_seed", 0);
  if (seed < 0) io::yaml_fail(f, root["draw_seed"], "draw_seed", "a seed >= 0");
  grid.draw_seed = static_cast<std::uint64_t>(seed);
  if (const YAML::Node race = root["race"]) {
    if (!race.IsScalar()) io::yaml_fail(f, race, "race", "true, pooled or false");
    try {
      grid.race = parse_race_mode(race.Scalar(), "race");
    } catch (const InputError&) {
      io::yaml_fail(f, race, "race", "true, pooled or false");
    }
  }
  if (grid.race != RaceMode::off && grid.draws < kRaceMinimumDraws) {
    io::yaml_fail(f, root["race"], "race", "draws >= " + std::to_string(kRaceMinimumDraws) + " (a race drops cells after 3 draws)");
  }
  if (root["fake"]) {
    const YAML::Node fake = section_map(f, root, "fake");
    io::yaml_check_keys(f, fake, {"noise", "common_noise"}, "fake");
    FakeNoise noise;
    noise.noise = io::yaml_get_or<double>(f, fake, "noise", 0.0);
    noise.common_noise = io::yaml_get_or<double>(f, fake, "common_noise", 0.0);
    if (!(noise.noise >= 0) || !(noise.common_noise >= 0)) io::yaml_fail(f, fake, "fake", "noise sizes >= 0");
    grid.fake = noise;
  }
  return grid;
}

std::string to_string(RaceMode mode) {
  switch (mode) {
    case RaceMode::per_sequence: return "per_sequence";
    case RaceMode::pooled: return "pooled";
    default: return "off";
  }
}

RaceMode parse_race_mode(const std::string& text, const std::string& where) {
  if (text == "true" || text == "per_sequence") return RaceMode::per_sequence;
  if (text == "pooled") return RaceMode::pooled;
  if (text == "false" || text == "off") return RaceMode::off;
  throw InputError(where, 0, text, "true, pooled or false");
}

Grid load_grid(const std::filesystem::path& file, const io::Catalog& catalog) {
  return io::yaml_guard(file.string(), [&] { return parse_grid(io::load_yaml_file(file), file, catalog); });
}

std::vector<std::vector<std::pair<std::string, YAML::Node>>> combinations(const Grid& grid) {
  std::vector<std::vector<std::pair<std::string, YAML::Node>>> result;
  if (grid.axes.empty()) return {{}};
  if (grid.combine == Combine::zip) {
    for (std::size_t i = 0; i < grid.axes.front().values.size(); ++i) {
      std::vector<std::pair<std::string, YAML::Node>> combination;
      for (const auto& axis : grid.axes) combination.emplace_back(axis.key, axis.values[i]);
      result.push_back(std::move(combination));
    }
    return result;
  }
  // Product: the first axis varies slowest, like nested loops written in axis order.
  std::vector<std::size_t> index(grid.axes.size(), 0);
  while (true) {
    std::vector<std::pair<std::string, YAML::Node>> combination;
    for (std::size_t a = 0; a < grid.axes.size(); ++a) combination.emplace_back(grid.axes[a].key, grid.axes[a].values[index[a]]);
    result.push_back(std::move(combination));
    std::size_t a = grid.axes.size();
    while (a > 0) {
      --a;
      if (++index[a] < grid.axes[a].values.size()) break;
      index[a] = 0;
      if (a == 0) return result;
    }
  }
}

}  // namespace es::sweep
