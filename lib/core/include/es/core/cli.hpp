#pragma once
// The one command-line convention of every es executable (tools and benchmarks): CLI11 flags; a
// bad flag or value prints CLI11's message and the hint to run --help, and exits 2 like any other
// bad input; --help exits 0. The same setting has the same flag name everywhere.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "es/core/error.hpp"

namespace es {

/// Parses argv into `app`. nullopt: go on; otherwise the exit code to return (0 after --help,
/// kExitInputError after a bad flag or value, with CLI11's message and hint on stderr).
inline std::optional<int> parse_flags(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitInputError;
  }
}

/// --catalog FILE: the catalog of sequences and sensors (sequences.yaml). --sequences, its former
/// name in some tools, stays as a hidden alias.
template <typename Path>
CLI::Option* add_catalog_flag(CLI::App& app, Path& file) {
  app.add_option("--sequences", file, "former name of --catalog")->group("");
  return app.add_option("--catalog", file, "catalog of sequences and sensors (sequences.yaml)");
}

/// --cases FILE and --only a,b: the realism cases (configs/realism.yaml) and the samples of them to
/// run (es-realism, es-probe-track).
inline void add_realism_case_flags(CLI::App& app, std::string& cases_path, std::string& only) {
  app.add_option("--cases", cases_path, "cases file (default configs/realism.yaml)");
  app.add_option("--only", only, "comma-separated samples to run (default: all)");
}

}  // namespace es
