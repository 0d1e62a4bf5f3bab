#pragma once
// The real per-run work: read the sequence (or render its es-sim twin once into a cache), slice
// its events into frames with the accumulator in memory, run the estimator, evaluate against
// ground truth.
#include <cstdint>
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

/// The sim cache's bound, bytes: $ES_SIM_CACHE_MAX_GB (GiB), else 24 GiB (the 10 full-length
/// replay twins take ~19 GB). InputError for a value that is not a positive number.
std::uint64_t sim_cache_max_bytes();

/// Removes complete twins of `cache_dir` (their `rendered` marker, whose time a hit refreshes) least
/// recently used first until the cache takes at most `max_bytes`; never `keep`, never a twin whose
/// lock another worker holds, never a twin still rendering. Returns how many it removed.
std::size_t prune_sim_cache(const std::filesystem::path& cache_dir, const std::filesystem::path& keep, std::uint64_t max_bytes);

/// Renders the twin of `sequence` (source sim) into the cache if it is not there yet, and returns
/// its ECD-layout directory. A hit refreshes the twin's time; a render then removes the least
/// recently used complete twins until the cache fits sim_cache_max_bytes() (never one a worker
/// holds the lock of). A twin being read holds no lock, but its time is the newest: set the bound
/// above what one sweep's twins take, or an old twin a slow run still reads can go.
std::filesystem::path materialize_sim_twin(const SequenceRef& sequence, const std::filesystem::path& sim_cache_dir);

}  // namespace es::sweep
