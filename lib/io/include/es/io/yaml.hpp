#pragma once
// YAML loading with errors that name the file and the line, as every other input error does.
#include <filesystem>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

namespace es::io {

/// Loads a YAML file; a missing file, a syntax error or a second document ("{}" then keys) becomes
/// an InputError with file and line.
YAML::Node load_yaml_file(const std::filesystem::path& path);

/// Throws InputError at the node's line: "FILE:LINE: expected EXPECTED, got "TEXT"".
[[noreturn]] void yaml_fail(const std::string& file, const YAML::Node& node, const std::string& key,
                            const std::string& expected);

/// Reads map[key] as T, or throws InputError naming the key. `required` = false returns fallback.
template <typename T>
T yaml_get(const std::string& file, const YAML::Node& map, const std::string& key);
template <typename T>
T yaml_get_or(const std::string& file, const YAML::Node& map, const std::string& key, const T& fallback);

/// Throws InputError naming the first key of `map` that is not in `allowed`.
void yaml_check_keys(const std::string& file, const YAML::Node& map, const std::set<std::string>& allowed,
                     const std::string& section);

/// An InputError for what yaml-cpp threw while reading `file`: its line, its message.
[[noreturn]] void throw_yaml_error(const std::string& file, const YAML::Exception& e);

/// Runs `read` (which walks YAML read from `file`) and turns what yaml-cpp throws on a document of
/// the wrong shape (a scalar subscripted, a map used as a string) into an InputError at its line.
template <typename Read>
auto yaml_guard(const std::string& file, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const YAML::Exception& e) {
    throw_yaml_error(file, e);
  }
}
/// Copies `overrides` over `base` key by key (recursively for maps), returning a new node.
YAML::Node yaml_merge(const YAML::Node& base, const YAML::Node& overrides);

}  // namespace es::io
