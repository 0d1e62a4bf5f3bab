#pragma once
// The real per-run work: read the sequence (or render its es-sim twin once into a cache), slice
// its events into frames with the accumulator in memory, run the estimator, evaluate against
// ground truth.
#include <filesystem>
#include <string>

#include "es/io/catalog.hpp"
#include "es/sweep/run.hpp"

namespace es::sweep {

/// The pipeline as a RunFunction over `catalog` (copied). Sim twins are rendered into
/// `sim_cache_dir`/<identity hash>/ once, under a lock, and reused by later runs and sweeps.
RunFunction make_pipeline_run(const io::Catalog& catalog, const std::filesystem::path& sim_cache_dir);

/// The default sim cache: user_cache_dir()/sim.
std::filesystem::path default_sim_cache_dir();

/// Renders the twin of `sequence` (source sim) into the cache if it is not there yet, and returns
/// its ECD-layout directory.
std::filesystem::path materialize_sim_twin(const SequenceRef& sequence, const std::filesystem::path& sim_cache_dir);

}  // namespace es::sweep
