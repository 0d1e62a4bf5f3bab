#pragma once
// Reading one option's YAML key with its range check, for the components' read(): a bad value is
// an InputError naming the file, the key's line, the key and what was expected. An absent key
// leaves the option as it is, so that each map read over the last changes only what it names.
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "es/io/yaml.hpp"

namespace es::vio::option_keys {

/// map[key] into `value`, any value of its type.
template <typename T>
void read(const std::string& file, const YAML::Node& map, const char* key, T& value) {
  if (map[key]) value = io::yaml_get<T>(file, map, key);
}

/// map[key] into `value`, which must be > 0.
template <typename T>
void read_positive(const std::string& file, const YAML::Node& map, const char* key, T& value) {
  if (!map[key]) return;
  const T v = io::yaml_get<T>(file, map, key);
  if (!(v > 0)) io::yaml_fail(file, map[key], key, "a positive number");
  value = v;
}

/// map[key] into `value`, which must be >= 0 (0 turns such options off).
inline void read_non_negative(const std::string& file, const YAML::Node& map, const char* key, double& value) {
  if (!map[key]) return;
  const double v = io::yaml_get<double>(file, map, key);
  if (!(v >= 0)) io::yaml_fail(file, map[key], key, "a number >= 0");
  value = v;
}

/// map[key] into `value`, an integer of at least `min`.
inline void read_at_least(const std::string& file, const YAML::Node& map, const char* key, int min, int& value) {
  if (!map[key]) return;
  const int v = io::yaml_get<int>(file, map, key);
  if (v < min)
    io::yaml_fail(file, map[key], key,
                  min == 0 ? "a non-negative integer" : "an integer of at least " + std::to_string(min));
  value = v;
}

/// The keys a component writes: what its keys() is, so that each key is named where it is read and
/// where it is written, and nowhere else (the round-trip tests hold the two together).
template <typename Options>
std::set<std::string> key_names(const Options& options) {
  YAML::Node map(YAML::NodeType::Map);
  options.write(map);
  std::set<std::string> names;
  for (const auto& entry : map) names.insert(entry.first.as<std::string>());
  return names;
}

}  // namespace es::vio::option_keys
