#include "es/sweep/plan.hpp"
#include "es/sweep/twins.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "es/core/atomic_file.hpp"
#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/core/text_file.hpp"
#include "es/io/dataset.hpp"
#include "es/io/yaml.hpp"
#include "es/sim/config.hpp"
#include "es/sweep/content_hash.hpp"
#include "es/sweep/sha256.hpp"
#include "es/vio/run_settings.hpp"

#ifndef ES_VERSION
#define ES_VERSION "unknown"
#endif

namespace es::sweep {
namespace {

using nlohmann::json;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open file (missing or unreadable)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

const char* source_name(SequenceSource source) { return source == SequenceSource::sim ? "sim" : "data"; }

json sequence_to_json(const SequenceRef& s) {
  return {{"name", s.name}, {"source", source_name(s.source)}, {"path", s.path.string()},
          {"sim_duration_s", s.sim_duration_s}, {"sensor", s.sensor}};
}

struct Overrides {
  YAML::Node accumulator;
  YAML::Node vio;
};

using Combination = std::vector<std::pair<std::string, YAML::Node>>;

/// The sequence's catalog accumulator settings, then the grid's base, then the combination's values.
Overrides overrides_for(const Grid& grid, const io::SequenceEntry& entry, const Combination& combination) {
  Overrides o{io::yaml_merge(entry.accumulator, grid.base_accumulator), YAML::Clone(grid.base_vio)};
  for (const auto& [key, value] : combination) {
    const auto dot = key.find('.');
    (key.compare(0, dot, "accumulator") == 0 ? o.accumulator : o.vio)[key.substr(dot + 1)] = YAML::Clone(value);
  }
  return o;
}

vio::RunSettings resolve_overrides(const io::Catalog& catalog, const std::string& sequence, const Overrides& o,
                                   const std::string& file) {
  vio::RunOverrides overrides;
  overrides.accumulator = o.accumulator;
  overrides.vio = o.vio;
  overrides.accumulator_file = overrides.vio_file = file;
  return vio::resolve(catalog, sequence, overrides);
}

json to_json(const vio::RunSettings& settings) { return yaml_to_json(vio::to_yaml(settings)); }

/// The resolved settings of one combination. A bad value is an InputError naming the grid file, the
/// axis and the value (found by resolving each of the combination's values alone over the base).
json resolve_combination(const Grid& grid, const io::Catalog& catalog, const io::SequenceEntry& entry,
                         const Combination& combination) {
  const std::string file = grid.file.string();
  try {
    return to_json(resolve_overrides(catalog, entry.name, overrides_for(grid, entry, combination), file));
  } catch (const InputError& error) {
    for (const auto& single : combination) {
      try {
        resolve_overrides(catalog, entry.name, overrides_for(grid, entry, {single}), file);
      } catch (const InputError& e) {
        throw InputError(file, single.second.Mark().line + 1, single.second.Scalar(),
                         "a valid value of axis " + single.first + " (" + e.expected() + ")");
      }
    }
    throw InputError(file, "the base settings for " + entry.name + " do not resolve: " + error.what());
  }
}

}  // namespace

vio::RunSettings resolve_run(const io::Catalog& catalog, const RunSpec& run) {
  const std::string where = "sweep run " + run.id;
  const Overrides o{json_to_yaml(run.settings.at("accumulator")), json_to_yaml(run.settings.at("vio"))};
  const vio::RunSettings settings = resolve_overrides(catalog, run.sequence.name, o, where);
  if (run.settings.contains("resolved") && to_json(settings) != run.settings.at("resolved")) {
    throw InputError(where, "the catalog's settings changed since the sweep was planned: plan it again");
  }
  return settings;
}

std::string es_version() { return std::string(ES_VERSION) + "+exe." + code_identity(); }

json yaml_scalar_to_json(const YAML::Node& scalar) {
  const std::string text = scalar.Scalar();
  std::int64_t integer = 0;
  double number = 0;
  if (parse_int64(text, integer)) return integer;
  if (parse_double(text, number)) return number;
  if (text == "true") return true;
  if (text == "false") return false;
  return text;
}

json yaml_to_json(const YAML::Node& node) {
  if (!node || node.IsNull()) return json::object();
  if (node.IsScalar()) return yaml_scalar_to_json(node);
  if (node.IsSequence()) {
    json list = json::array();
    for (const auto& item : node) list.push_back(yaml_to_json(item));
    return list;
  }
  json map = json::object();
  for (const auto& entry : node) map[entry.first.as<std::string>()] = yaml_to_json(entry.second);
  return map;
}

YAML::Node json_to_yaml(const json& value) {
  if (value.is_object()) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& [key, item] : value.items()) map[key] = json_to_yaml(item);
    return map;
  }
  if (value.is_array()) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (const auto& item : value) list.push_back(json_to_yaml(item));
    return list;
  }
  if (value.is_string()) return YAML::Node(value.get<std::string>());
  return YAML::Node(value.dump());  // numbers and booleans: JSON text is valid YAML text
}

json sequence_identity(const SequenceRef& sequence) {
  json identity = {{"name", sequence.name}, {"source", source_name(sequence.source)}, {"sensor", sequence.sensor}};
  if (sequence.source == SequenceSource::sim) {
    identity["config"] = read_text(sequence.path);
    // es-sim takes the sensor (camera, IMU noise) from the default catalog: a twin rendered under
    // another catalog is another twin.
    identity["catalog"] = read_text(default_sequences_yaml());
    identity["duration_s"] = sequence.sim_duration_s;
    // A twin replaying a recorded trajectory (the shared ground truth) depends on that file too.
    const sim::SimConfig config = sim::load_sim_config(sequence.path, std::nullopt, std::nullopt);
    if (!config.replay_file.empty()) identity["replay"] = file_content_hash(config.replay_file);
    return identity;
  }
  identity["dir"] = std::filesystem::absolute(sequence.path).lexically_normal().string();
  // Every file the pipeline reads, by content (file_content_hash caches digests by size, inode,
  // mtime and ctime).
  for (const char* name : {"events.txt", "imu.txt", "groundtruth.txt", "calib.txt"}) {
    const std::filesystem::path file = sequence.path / name;
    identity[name] = std::filesystem::exists(file) ? json(file_content_hash(file)) : json("missing");
  }
  return identity;
}

std::string run_key(const SequenceRef& sequence, const json& settings, const std::string& version) {
  const json material = {{"sequence", sequence_identity(sequence)}, {"settings", settings}, {"version", version}};
  return sha256_hex(material.dump());  // nlohmann objects are key-sorted: the dump is canonical
}

Plan make_plan(const Grid& grid, const io::Catalog& catalog, const std::string& runner, const std::string& version) {
  Plan plan;
  plan.version = version;
  plan.runner = runner;
  plan.metric = grid.metric;
  plan.heatmap = grid.heatmap;
  for (const auto& axis : grid.axes) plan.swept_keys.push_back(axis.key);
  plan.draws = grid.draws;
  plan.draw_seed = grid.draw_seed;
  plan.race = grid.race;
  const auto all_combinations = combinations(grid);
  plan.cells = all_combinations.size();
  const std::vector<double> fractions = draw_fractions(grid.draws, grid.draw_seed);
  for (const auto& name : grid.sequences) {
    const io::SequenceEntry& entry = *catalog.find(name);
    SequenceRef sequence{name, grid.source, {}, grid.sim_duration_s, entry.sensor};
    if (grid.source == SequenceSource::sim) {
      sequence.path = choose_twin(entry, catalog.file()).config;
    } else {
      sequence.path = io::find_sequence(grid.data_root, name);  // a directory, NAME.zip or NAME.bag
    }
    std::vector<RunSpec> cells;  // draw 0 of each combination; the other draws copy it
    for (std::size_t c = 0; c < all_combinations.size(); ++c) {
      const auto& combination = all_combinations[c];
      RunSpec run;
      const Overrides overrides = overrides_for(grid, entry, combination);
      for (const auto& [key, value] : combination) run.swept.emplace_back(key, value.Scalar());
      run.settings = {{"accumulator", yaml_to_json(overrides.accumulator)},
                      {"vio", yaml_to_json(overrides.vio)},
                      {"evaluation", yaml_to_json(catalog.evaluation())},
                      {"resolved", resolve_combination(grid, catalog, entry, combination)}};
      if (grid.fake) run.settings["fake"] = {{"noise", grid.fake->noise}, {"common_noise", grid.fake->common_noise}};
      run.cell = c;
      run.sequence = sequence;
      cells.push_back(std::move(run));
    }
    // Draw by draw, so that a sweep stopped early has whole draws, and a race's round is a draw.
    for (std::size_t k = 0; k < grid.draws; ++k) {
      for (RunSpec run : cells) {
        const double rate_hz = run.settings.at("resolved").at("accumulator").at("frame_rate_hz").get<double>();
        run.draw = k;
        run.draw_offset_ns = vio::draw_offset_ns(fractions[k], rate_hz);
        run.settings["draw"] = {{"index", k}, {"offset_ns", run.draw_offset_ns}};
        run.index = plan.runs.size();
        run.key = run_key(sequence, run.settings, version + "/runner=" + runner);
        run.id = name + "-" + run.key.substr(0, 12);
        plan.runs.push_back(std::move(run));
      }
    }
  }
  return plan;
}

json to_json(const Plan& plan) {
  json runs = json::array();
  for (const auto& run : plan.runs) {
    json swept = json::array();
    for (const auto& [key, value] : run.swept) swept.push_back({key, value});
    runs.push_back({{"index", run.index}, {"id", run.id}, {"key", run.key}, {"sequence", sequence_to_json(run.sequence)},
                    {"swept", swept}, {"cell", run.cell}, {"draw", run.draw}, {"draw_offset_ns", run.draw_offset_ns},
                    {"settings", run.settings}});
  }
  return {{"version", plan.version}, {"runner", plan.runner}, {"swept_keys", plan.swept_keys}, {"metric", plan.metric},
          {"heatmap", plan.heatmap}, {"draws", plan.draws}, {"draw_seed", plan.draw_seed}, {"race", to_string(plan.race)},
          {"cells", plan.cells}, {"runs", runs}};
}

Plan plan_from_json(const json& manifest, const std::string& file) {
  try {
    Plan plan;
    plan.version = manifest.at("version").get<std::string>();
    plan.runner = manifest.at("runner").get<std::string>();
    plan.swept_keys = manifest.at("swept_keys").get<std::vector<std::string>>();
    plan.metric = manifest.at("metric").get<std::string>();
    plan.heatmap = manifest.at("heatmap").get<std::vector<std::string>>();
    // A manifest from before draws: one draw per cell, no race (its runs are collected as they are).
    plan.draws = manifest.value("draws", std::size_t{1});
    plan.draw_seed = manifest.value("draw_seed", std::uint64_t{0});
    plan.race = parse_race_mode(manifest.value("race", std::string("off")), file);
    const bool has_cells = manifest.contains("cells");
    plan.cells = manifest.value("cells", std::size_t{0});
    for (const auto& item : manifest.at("runs")) {
      RunSpec run;
      run.index = item.at("index").get<std::size_t>();
      run.id = item.at("id").get<std::string>();
      run.key = item.at("key").get<std::string>();
      const json& s = item.at("sequence");
      run.sequence.name = s.at("name").get<std::string>();
      run.sequence.source = s.at("source").get<std::string>() == "sim" ? SequenceSource::sim : SequenceSource::data;
      run.sequence.path = s.at("path").get<std::string>();
      run.sequence.sim_duration_s = s.at("sim_duration_s").get<double>();
      run.sequence.sensor = s.at("sensor").get<std::string>();
      for (const auto& pair : item.at("swept")) run.swept.emplace_back(pair.at(0).get<std::string>(), pair.at(1).get<std::string>());
      run.cell = item.value("cell", std::size_t{0});
      run.draw = item.value("draw", std::size_t{0});
      run.draw_offset_ns = item.value("draw_offset_ns", Nanoseconds{0});
      if (!has_cells) {  // before draws: a sequence's runs are its cells, in order
        run.cell = static_cast<std::size_t>(std::count_if(plan.runs.begin(), plan.runs.end(), [&](const RunSpec& r) {
          return r.sequence.name == run.sequence.name;
        }));
        plan.cells = std::max(plan.cells, run.cell + 1);
      }
      run.settings = item.at("settings");
      if (run.index != plan.runs.size()) throw InputError(file, "run " + run.id + " is out of order");
      plan.runs.push_back(std::move(run));
    }
    return plan;
  } catch (const json::exception& e) {
    throw InputError(file, std::string("not a sweep manifest: ") + e.what());
  }
}

void write_plan(const std::filesystem::path& dir, const Plan& plan) {
  write_file_atomic(dir / "manifest.json", to_json(plan).dump(1) + "\n");
}

Plan read_plan(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "manifest.json";
  const std::string text = read_text(file);
  json manifest;
  try {
    manifest = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(file.string(), std::string("not valid JSON: ") + e.what());
  }
  return plan_from_json(manifest, file.string());
}

std::filesystem::path run_dir(const std::filesystem::path& sweep_dir, const RunSpec& run) {
  return sweep_dir / "runs" / run.id;
}

}  // namespace es::sweep
