#include "es/io/catalog.hpp"

#include <cmath>

#include "es/core/error.hpp"
#include "es/core/paths.hpp"
#include "es/io/yaml.hpp"

namespace es::io {
namespace {

SensorInfo parse_sensor(const std::string& file, const std::string& name, const YAML::Node& node) {
  SensorInfo s;
  s.name = name;
  s.width = yaml_get<int>(file, node, "width");
  s.height = yaml_get<int>(file, node, "height");
  if (s.width <= 0 || s.height <= 0) yaml_fail(file, node["width"], "width", "a positive sensor size");
  if (const YAML::Node cam = node["camera"]) {
    PinholeRadtan c;
    c.width = s.width;
    c.height = s.height;
    c.fx = yaml_get<double>(file, cam, "fx");
    c.fy = yaml_get<double>(file, cam, "fy");
    c.cx = yaml_get<double>(file, cam, "cx");
    c.cy = yaml_get<double>(file, cam, "cy");
    c.k1 = yaml_get_or<double>(file, cam, "k1", 0.0);
    c.k2 = yaml_get_or<double>(file, cam, "k2", 0.0);
    c.p1 = yaml_get_or<double>(file, cam, "p1", 0.0);
    c.p2 = yaml_get_or<double>(file, cam, "p2", 0.0);
    c.k3 = yaml_get_or<double>(file, cam, "k3", 0.0);
    s.camera = c;
  }
  if (node["body_T_cam"]) {
    const auto m = yaml_get<std::vector<double>>(file, node, "body_T_cam");
    if (m.size() != 16) yaml_fail(file, node["body_T_cam"], "body_T_cam", "16 numbers (row-major 4x4)");
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) s.body_T_cam(r, c) = m[static_cast<std::size_t>(4 * r + c)];
  }
  auto read_imu = [&](const YAML::Node& imu, ImuNoise& n) {
    n.rate_hz = yaml_get_or<double>(file, imu, "rate_hz", n.rate_hz);
    n.acc_n = yaml_get_or<double>(file, imu, "acc_n", n.acc_n);
    n.gyr_n = yaml_get_or<double>(file, imu, "gyr_n", n.gyr_n);
    n.acc_w = yaml_get_or<double>(file, imu, "acc_w", n.acc_w);
    n.gyr_w = yaml_get_or<double>(file, imu, "gyr_w", n.gyr_w);
    n.g_norm = yaml_get_or<double>(file, imu, "g_norm", n.g_norm);
  };
  if (const YAML::Node imu = node["imu"]) read_imu(imu, s.imu);
  s.imu_sensor = s.imu;
  if (const YAML::Node imu = node["imu_sensor"]) {
    read_imu(imu, s.imu_sensor);
    s.imu_sensor_time_offset_s = yaml_get_or<double>(file, imu, "time_offset_s", 0.0);
  }
  if (const YAML::Node topics = node["topics"]) {
    if (!topics.IsMap()) yaml_fail(file, topics, "topics", "a map of bag topics (events, imu, image, camera_info, pose)");
    yaml_check_keys(file, topics, {"events", "imu", "image", "camera_info", "pose"}, "topics");
    for (auto [key, field] : {std::pair<const char*, std::string*>{"events", &s.topics.events}, {"imu", &s.topics.imu},
                              {"image", &s.topics.image}, {"camera_info", &s.topics.camera_info}, {"pose", &s.topics.pose}}) {
      *field = yaml_get_or<std::string>(file, topics, key, *field);
    }
  }
  s.td_s = yaml_get_or<double>(file, node, "td", 0.0);
  s.estimate_td = yaml_get_or<bool>(file, node, "estimate_td", false);
  s.groundtruth_rate_hz = yaml_get_or<double>(file, node, "groundtruth_rate_hz", s.groundtruth_rate_hz);
  s.aps_rate_hz = yaml_get_or<double>(file, node, "aps_rate_hz", s.aps_rate_hz);
  return s;
}

PaperResult parse_result(const std::string& file, const YAML::Node& node, const std::string& key) {
  const YAML::Node r = node[key];
  if (!r) yaml_fail(file, node, key, "a Table 1 entry {position_pct, yaw_deg_per_m}");
  return {yaml_get<double>(file, r, "position_pct"), yaml_get<double>(file, r, "yaw_deg_per_m")};
}

// A figure of an error: finite and not negative.
double parse_error_figure(const std::string& file, const YAML::Node& map, const std::string& key) {
  const double value = yaml_get<double>(file, map, key);
  if (!std::isfinite(value) || value < 0) yaml_fail(file, map[key], key, "a finite error, at least 0");
  return value;
}

PeerResult parse_peer_result(const std::string& file, const YAML::Node& node, const std::string& key) {
  const YAML::Node r = node[key];
  const std::string expected = "{position_pct, yaw_deg_per_m and/or yaw_deg_per_m_range: [lowest, highest]}";
  if (!r || !r.IsMap()) yaml_fail(file, r ? r : node, key, "VINS-Fusion's medians " + expected);
  yaml_check_keys(file, r, {"position_pct", "yaw_deg_per_m", "yaw_deg_per_m_range"}, key);
  PeerResult p;
  p.position_pct = parse_error_figure(file, r, "position_pct");
  if (r["yaw_deg_per_m"]) p.yaw_deg_per_m = parse_error_figure(file, r, "yaw_deg_per_m");
  if (const YAML::Node range = r["yaw_deg_per_m_range"]) {
    const auto v = yaml_get<std::vector<double>>(file, r, "yaw_deg_per_m_range");
    if (v.size() != 2 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || v[0] < 0 || v[0] > v[1])
      yaml_fail(file, range, "yaw_deg_per_m_range", "[lowest, highest]: two finite errors, 0 <= lowest <= highest");
    p.yaw_deg_per_m_range = std::pair{v[0], v[1]};
  }
  if (!p.yaw_deg_per_m && !p.yaw_deg_per_m_range) yaml_fail(file, r, key, "a yaw: " + expected);
  if (p.yaw_deg_per_m && p.yaw_deg_per_m_range &&
      (*p.yaw_deg_per_m < p.yaw_deg_per_m_range->first || *p.yaw_deg_per_m > p.yaw_deg_per_m_range->second))
    yaml_fail(file, r["yaw_deg_per_m"], "yaw_deg_per_m", "a median within yaw_deg_per_m_range");
  return p;
}

PeerFigures parse_peer_figures(const std::string& file, const YAML::Node& node) {
  if (!node.IsMap()) yaml_fail(file, node, "vins_fusion", "a map {events, images}");
  yaml_check_keys(file, node, {"events", "images"}, "vins_fusion");
  return {parse_peer_result(file, node, "events"), parse_peer_result(file, node, "images")};
}

}  // namespace

Catalog Catalog::load(const std::filesystem::path& path) {
  return yaml_guard(path.string(), [&] { return load_checked(path); });
}

Catalog Catalog::load_checked(const std::filesystem::path& path) {
  Catalog c;
  c.file_ = path;
  const std::string file = path.string();
  c.root_ = load_yaml_file(path);
  const YAML::Node sensors = c.root_["sensors"];
  if (!sensors || !sensors.IsMap()) yaml_fail(file, c.root_, "sensors", "a map of sensors");
  for (const auto& entry : sensors) {
    c.sensors_.push_back(parse_sensor(file, entry.first.as<std::string>(), entry.second));
  }
  c.estimator_ = c.root_["estimator"];
  c.evaluation_ = c.root_["evaluation"];
  const YAML::Node defaults = c.root_["accumulator_defaults"];
  const YAML::Node sequences = c.root_["sequences"];
  if (!sequences || !sequences.IsMap()) yaml_fail(file, c.root_, "sequences", "a map of sequences");
  for (const auto& entry : sequences) {
    const YAML::Node& node = entry.second;
    SequenceEntry s;
    s.name = entry.first.as<std::string>();
    s.sensor = yaml_get<std::string>(file, node, "sensor");
    c.sensor(s.sensor);  // must exist
    s.scene = yaml_get_or<std::string>(file, node, "scene", "");
    s.motion = yaml_get_or<std::string>(file, node, "motion", "");
    s.url = yaml_get_or<std::string>(file, node, "url", "");
    const std::string twin = yaml_get_or<std::string>(file, node, "sim_twin", "");
    if (!twin.empty()) s.sim_twin = path.parent_path() / twin;
    const std::string fallback = yaml_get_or<std::string>(file, node, "sim_twin_fallback", "");
    if (!fallback.empty()) s.sim_twin_fallback = path.parent_path() / fallback;
    s.accumulator = yaml_merge(defaults, node["accumulator"]);
    const YAML::Node table1 = node["table1"];
    if (!table1) yaml_fail(file, node, "table1", "the sequence's Table 1 results");
    s.proposed = parse_result(file, table1, "proposed");
    s.state_of_the_art = parse_result(file, table1, "state_of_the_art");
    if (const YAML::Node peer = node["vins_fusion"]) s.vins_fusion = parse_peer_figures(file, peer);
    c.sequences_.push_back(std::move(s));
  }
  return c;
}

Catalog Catalog::load_default() { return load(default_sequences_yaml()); }

const SequenceEntry* Catalog::find(std::string_view name) const {
  for (const auto& s : sequences_)
    if (s.name == name) return &s;
  return nullptr;
}

const SensorInfo& Catalog::sensor(std::string_view name) const {
  for (const auto& s : sensors_)
    if (s.name == name) return s;
  throw InputError(file_.string(), "no sensor named '" + std::string(name) + "' under 'sensors'");
}

}  // namespace es::io
