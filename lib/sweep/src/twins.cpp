#include "es/sweep/twins.hpp"

#include <fstream>

#include <nlohmann/json.hpp>

#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/io/yaml.hpp"

namespace es::sweep {

std::string twin_motion(const std::filesystem::path& config) {
  const YAML::Node root = io::load_yaml_file(config);
  const YAML::Node motion = root["motion"];
  return motion && motion["type"] ? io::yaml_get<std::string>(config.string(), motion, "type") : std::string("analytic");
}

TwinChoice choose_twin(const io::SequenceEntry& entry, const std::filesystem::path& catalog_file) {
  if (entry.sim_twin.empty()) throw InputError(catalog_file.string(), "sequence " + entry.name + " has no sim_twin");
  TwinChoice choice;
  choice.fallback = !shared_dir() && !entry.sim_twin_fallback.empty();
  choice.config = choice.fallback ? entry.sim_twin_fallback : entry.sim_twin;
  choice.motion = twin_motion(choice.config);
  return choice;
}

std::string describe_sequence_motion(const std::filesystem::path& sequence_dir) {
  std::ifstream in(sequence_dir / "sim.json");
  if (!in) return "recorded";
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception&) {
    return "es-sim render (unreadable sim.json)";
  }
  const auto& motion = j.value("motion", nlohmann::json::object());
  const std::string type = motion.value("type", "analytic");
  std::string text = "es-sim twin " + j.value("name", std::string("?")) + ", ";
  if (type == "replay") return text + "replaying " + motion.value("file", std::string("?"));
  return text + "analytic motion (the fallback without the shared data)";
}

}  // namespace es::sweep
