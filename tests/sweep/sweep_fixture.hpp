#pragma once
// Shared by the sweep tests: a fresh temporary directory and a grid written into it.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "es/io/catalog.hpp"

namespace es::sweep::testing_support {

/// The repository's sequences.yaml, loaded once.
inline const io::Catalog& catalog() {
  static const io::Catalog c = io::Catalog::load_default();
  return c;
}

inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    ("es_sweep_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::filesystem::path write_text(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path;
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// A data-source grid over two catalog sequences whose directories need not exist: the fake
/// runner never reads them.
inline std::string two_sequence_grid(const std::filesystem::path& data_root) {
  return "sequences: [poster_6dof, boxes_6dof]\n"
         "source: data\n"
         "data_root: " + data_root.string() + "\n"
         "axes:\n"
         "  accumulator.event_window_size: [5000, 10000, 15000]\n"
         "  accumulator.event_contribution: [0.2, 0.33]\n"
         "combine: product\n"
         "metric: mean_position_error_pct\n"
         "heatmap: [accumulator.event_window_size, accumulator.event_contribution]\n";
}

}  // namespace es::sweep::testing_support
