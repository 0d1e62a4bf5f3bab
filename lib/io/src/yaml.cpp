#include "es/io/yaml.hpp"

#include <fstream>
#include <iterator>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

#include "es/core/error.hpp"

namespace es::io {

namespace {

// Counts what one document of a parse holds: whether any event other than a null came, and where.
class DocumentProbe : public YAML::EventHandler {
 public:
  bool has_content = false;
  YAML::Mark mark;
  void OnDocumentStart(const YAML::Mark& m) override { mark = m; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { content(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { content(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    content(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    content(m);
  }
  void OnMapEnd() override {}

 private:
  void content(const YAML::Mark& m) {
    if (!has_content) mark = m;
    has_content = true;
  }
};

}  // namespace

YAML::Node load_yaml_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open file (missing or unreadable)");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    std::istringstream first(text);
    YAML::Node document = YAML::Load(first);
    // yaml-cpp ends a document where a flow collection closes: "{}" with keys on the lines after
    // it is two documents, of which YAML::Load returns the first, the keys silently dropped. And
    // on a stray token (a line starting with ",") it reads empty documents without end, which
    // YAML::LoadAll collects until memory runs out. So a second pass looks at one more document
    // only: every es file is one document.
    std::istringstream again(text);
    YAML::Parser parser(again);
    DocumentProbe skipped, second;
    if (parser.HandleNextDocument(skipped) && parser.HandleNextDocument(second)) {
      const auto line = static_cast<std::size_t>(second.mark.line + 1);
      if (second.has_content)
        throw InputError(path.string(), line, "a second YAML document", "one document (nothing after the first one's end)");
      throw InputError(path.string(), line, "text YAML reads as empty documents", "valid YAML (a stray ',' or flow token?)");
    }
    return document;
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
