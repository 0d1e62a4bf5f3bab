// es-fuzz: a deterministic mutation fuzzer for the input parsers. Each input is a corpus file
// (fuzz/corpus/TARGET/) with a few seeded mutations (byte flips, inserts, deletions, repeated
// chunks, tokens parsers trip on), written to a file and handed to the public parse function.
// Every input must be parsed or rejected with an es::InputError: any other exception fails the
// run (exit 1); a crash, a hang (ctest's timeout) or a sanitizer report (ES_SANITIZE) fails it too.
//   es-fuzz TARGET --corpus DIR [--inputs N] [--seed S]
// Targets: events imu groundtruth calib tum images settings vio grid catalog, and the archive forms
// bag (a ROS 1 bag: the storage library's chunks and indices, then the messages' decoders) and zip
// (the archive's directory and entries, then the text parsers), each read whole: every stream
// opened, every event and image decoded.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include "es/accumulator/settings.hpp"
#include "es/core/cli.hpp"
#include "es/core/error.hpp"
#include "es/core/tool.hpp"
#include "es/io/catalog.hpp"
#include "es/io/dataset.hpp"
#include "es/io/sequence.hpp"
#include "es/io/tum.hpp"
#include "es/sweep/grid.hpp"
#include "es/vio/vio_config.hpp"

namespace {

using Parser = std::function<void(const std::filesystem::path&)>;

/// Every stream of a sequence in archive form, read to its end as a run would read it. A stream's
/// InputError does not stop the others (so a damaged IMU topic still lets the events be decoded);
/// the first is rethrown at the end.
void read_whole_dataset(const std::filesystem::path& file) {
  const auto dataset = es::io::open_dataset(file);
  std::optional<es::InputError> first;
  const auto stream = [&first](const auto& read) {
    try {
      read();
    } catch (const es::InputError& e) {
      if (!first) first = e;
    }
  };
  if (dataset->has_events()) {
    stream([&] {
      const auto events = dataset->events(240, 180, {});
      es::Events batch;
      while (events->next(batch)) {
      }
    });
  }
  if (dataset->has_imu()) stream([&] { dataset->imu(); });
  if (dataset->has_groundtruth()) stream([&] { dataset->groundtruth(); });
  if (dataset->has_calib()) stream([&] { dataset->calib(240, 180); });
  if (dataset->has_images()) {
    stream([&] {
      cv::Mat gray;
      for (const es::io::ImageEntry& image : dataset->images()) es::io::load_image_gray(image, gray);
    });
  }
  if (first) throw *first;
}

/// The name a target's input is written under: the parsers know some files by name or extension.
std::string input_name(const std::string& target) {
  if (target == "catalog") return "sequences.yaml";  // the grid names catalog sequences
  if (target == "bag") return "sequence.bag";
  if (target == "zip") return "sequence.zip";
  return target + ".txt";
}

std::map<std::string, Parser> parsers(const es::io::Catalog& catalog) {
  es::io::ReadOptions events;
  events.use_cache = false;
  return {
      {"events", [events](const auto& f) { es::io::read_events(f, events); }},
      {"imu", [](const auto& f) { es::io::read_imu(f); }},
      {"groundtruth", [](const auto& f) { es::io::read_tum(f); }},
      {"tum", [](const auto& f) { es::io::read_tum(f); }},
      {"calib", [](const auto& f) { es::io::read_calib(f, 240, 180); }},
      {"images", [](const auto& f) { es::io::read_images(f); }},
      {"settings", [](const auto& f) { es::accumulator::load_settings_file(f, {}); }},
      {"vio", [&catalog](const auto& f) {
         es::vio::make_vio_config(catalog, "DAVIS240C", es::vio::read_vio_overrides(f.string()), f.string());
       }},
      {"grid", [&catalog](const auto& f) { es::sweep::load_grid(f, catalog); }},
      {"catalog", [](const auto& f) { es::io::Catalog::load(f); }},
      {"bag", read_whole_dataset},
      {"zip", read_whole_dataset},
  };
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string mutate(std::string s, std::mt19937_64& rng) {
  static const std::vector<std::string> tokens = {
      "-",  "nan", "inf", "1e309", "-1e309", "0", "-0", "\n", "\r\n", " ", "\t", ":", ": ", "[", "]", "{", "}", ",",
      "#",  "'",   "\"",  "&a",    "*a",     "!!binary", "9999999999999999999999", "0.0000000001", "~", "null", "-1",
      "1.", ".5", "e5", "\x00", "\xff", "- ", "? "};
  const int count = 1 + static_cast<int>(rng() % 8);
  for (int i = 0; i < count; ++i) {
    const std::size_t at = s.empty() ? 0 : rng() % (s.size() + 1);
    switch (rng() % 6) {
      case 0:
        if (!s.empty()) s[at % s.size()] = static_cast<char>(rng() % 256);
        break;
      case 1:
        s.insert(at, 1, static_cast<char>(rng() % 256));
        break;
      case 2:
        if (!s.empty()) s.erase(at % s.size(), 1 + rng() % 16);
        break;
      case 3: {
        if (s.empty()) break;
        const std::size_t from = rng() % s.size();
        s.insert(at, s.substr(from, 1 + rng() % 64));
        break;
      }
      case 4:
        s.insert(at, tokens[rng() % tokens.size()]);
        break;
      default:
        if (!s.empty()) s.resize(at % s.size());  // truncated
        break;
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  return es::run_tool("es-fuzz", [&] {
    CLI::App app{"Feeds mutated corpus files to one input parser; every rejection must be an es::InputError"};
    std::string target, corpus_dir;
    long inputs = 1000;
    std::uint64_t seed = 1;
    app.add_option("TARGET", target, "events imu groundtruth calib tum images settings vio grid catalog bag zip")->required();
    app.add_option("--corpus", corpus_dir, "directory of seed inputs")->required()->check(CLI::ExistingDirectory);
    app.add_option("--inputs", inputs, "mutated inputs to try")->check(CLI::PositiveNumber);
    app.add_option("--seed", seed, "seed of the mutations");
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;

    const es::io::Catalog catalog = es::io::Catalog::load_default();
    const auto all = parsers(catalog);
    const auto parser = all.find(target);
    if (parser == all.end()) throw es::InputError("TARGET", "unknown fuzz target '" + target + "'");
    std::vector<std::string> seeds;
    for (const auto& entry : std::filesystem::directory_iterator(corpus_dir)) seeds.push_back(entry.path().string());
    std::sort(seeds.begin(), seeds.end());
    if (seeds.empty()) throw es::InputError(corpus_dir, "empty corpus");
    std::vector<std::string> texts;
    for (const auto& s : seeds) texts.push_back(read_file(s));

    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("es-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::filesystem::path input = dir / input_name(target);
    std::mt19937_64 rng(seed);
    long accepted = 0, rejected = 0;
    for (long i = 0; i < inputs; ++i) {
      const std::string& base = texts[static_cast<std::size_t>(i) % texts.size()];
      const std::string text = i < static_cast<long>(texts.size()) ? base : mutate(base, rng);
      { std::ofstream(input, std::ios::binary) << text; }
      try {
        parser->second(input);
        ++accepted;
      } catch (const es::InputError&) {
        ++rejected;
      } catch (const std::exception& e) {
        std::cerr << "es-fuzz " << target << ": input " << i << " was rejected by a " << typeid(e).name()
                  << ", not an es::InputError: " << e.what() << "\n";
        std::cerr << "es-fuzz " << target << ": the input is kept in " << input.string() << "\n";
        return es::kExitFailure;
      }
    }
    std::filesystem::remove_all(dir);
    std::cout << "es-fuzz " << target << ": " << inputs << " inputs, " << accepted << " accepted, " << rejected
              << " rejected with an InputError\n";
    return 0;
  });
}
