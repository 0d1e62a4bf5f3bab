#include "es/io/yaml.hpp"

#include <fstream>
#include <vector>

#include "es/core/error.hpp"

namespace es::io {

YAML::Node load_yaml_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "cannot open file (missing or unreadable)");
  try {
    // yaml-cpp ends a document where a flow collection closes: "{}" with keys on the lines after
    // it is two documents, and YAML::Load returned the first alone, the keys silently dropped.
    // Every es file is one document, so a second one is an error at its line.
    std::vector<YAML::Node> documents = YAML::LoadAll(in);
    if (documents.empty()) return YAML::Node();
    if (documents.size() > 1) {
      throw InputError(path.string(), static_cast<std::size_t>(documents[1].Mark().line + 1),
                       "a second YAML document", "one document (nothing after the first one's end)");
    }
    return documents.front();
  } catch (const YAML::Exception& e) {
    throw InputError(path.string(), static_cast<std::size_t>(e.mark.line + 1), e.msg, "valid YAML");
  }
}

void throw_yaml_error(const std::string& file, const YAML::Exception& e) {
  throw InputError(file, static_cast<std::size_t>(e.mark.line + 1), e.msg, "a document of the expected shape");
}

void yaml_fail(const std::string& file, const YAML::Node& node, const std::string& key, const std::string& expected) {
  std::string text;
  if (node && node.IsScalar()) {
    text = node.Scalar();
  } else if (node) {
    text = YAML::Dump(node);
  }
  const std::size_t line = node ? static_cast<std::size_t>(node.Mark().line + 1) : 0;
  throw InputError(file, line, key + ": " + text, expected + " for '" + key + "'");
}

template <typename T>
T yaml_get(const std::string& file, const YAML::Node& map, const std::string& key) {
  const YAML::Node node = map[key];
  if (!node) {
    throw InputError(file, static_cast<std::size_t>(map.Mark().line + 1), key, "a value for the required key '" + key + "'");
  }
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    yaml_fail(file, node, key, "a value of the right type");
  }
}

template <typename T>
T yaml_get_or(const std::string& file, const YAML::Node& map, const std::string& key, const T& fallback) {
  if (!map || !map[key]) return fallback;
  return yaml_get<T>(file, map, key);
}

#define ES_YAML_INSTANTIATE(T)                                                                  \
  template T yaml_get<T>(const std::string&, const YAML::Node&, const std::string&);           \
  template T yaml_get_or<T>(const std::string&, const YAML::Node&, const std::string&, const T&);
ES_YAML_INSTANTIATE(double)
ES_YAML_INSTANTIATE(int)
ES_YAML_INSTANTIATE(long)
ES_YAML_INSTANTIATE(long long)
ES_YAML_INSTANTIATE(bool)
ES_YAML_INSTANTIATE(std::string)
ES_YAML_INSTANTIATE(std::vector<double>)
#undef ES_YAML_INSTANTIATE

void yaml_check_keys(const std::string& file, const YAML::Node& map, const std::set<std::string>& allowed,
                     const std::string& section) {
  if (!map) return;
  if (!map.IsMap()) yaml_fail(file, map, section, "a map of settings");
  for (const auto& entry : map) {
    const std::string key = entry.first.as<std::string>();
    if (allowed.count(key) == 0) {
      std::string list;
      for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
      throw InputError(file, static_cast<std::size_t>(entry.first.Mark().line + 1), key,
                       "a known key of '" + section + "' (" + list + ")");
    }
  }
}

YAML::Node yaml_merge(const YAML::Node& base, const YAML::Node& overrides) {
  if (!overrides || overrides.IsNull()) return YAML::Clone(base);
  if (!base || !base.IsMap() || !overrides.IsMap()) return YAML::Clone(overrides);
  YAML::Node merged = YAML::Clone(base);
  for (const auto& entry : overrides) {
    const std::string key = entry.first.as<std::string>();
    merged[key] = yaml_merge(merged[key], entry.second);
  }
  return merged;
}

}  // namespace es::io
