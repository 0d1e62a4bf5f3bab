#include "es/sweep/pipeline.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <memory>

#include "es/core/atomic_file.hpp"
#include "es/core/paths.hpp"
#include "es/io/cache_bound.hpp"
#include "es/sweep/results.hpp"
#include "es/sweep/sha256.hpp"

#include "es/eval/evaluate.hpp"
#include "es/eval/plot.hpp"
#include "es/io/sequence.hpp"
#include "es/vio/run.hpp"
#include "es/sim/config.hpp"
#include "es/sim/simulate.hpp"

namespace es::sweep {

std::filesystem::path default_sim_cache_dir() { return user_cache_dir() / "sim"; }

namespace {

std::uint64_t directory_bytes(const std::filesystem::path& dir) {
  std::uint64_t bytes = 0;
  std::error_code error;
  for (std::filesystem::recursive_directory_iterator it(dir, error), end; !error && it != end; it.increment(error)) {
    std::error_code size_error;
    if (!it->is_regular_file(size_error)) continue;
    const std::uint64_t size = it->file_size(size_error);
    if (!size_error) bytes += size;
  }
  return bytes;
}

}  // namespace

std::size_t prune_sim_cache(const std::filesystem::path& cache_dir, const std::filesystem::path& keep, std::uint64_t max_bytes) {
  std::vector<io::CacheEntry> entries;
  std::error_code error;
  for (std::filesystem::directory_iterator it(cache_dir, error), end; !error && it != end; it.increment(error)) {
    std::error_code time_error;
    const auto time = std::filesystem::last_write_time(it->path() / "rendered", time_error);
    if (time_error) continue;  // being rendered, or a render that failed: not a twin yet
    entries.push_back({it->path(), time, directory_bytes(it->path())});
  }
  return io::prune_least_recently_used(std::move(entries), max_bytes, keep, [](const io::CacheEntry& e) {
    const int fd = ::open((e.path / "lock").c_str(), O_RDWR | O_CLOEXEC);
    if (fd < 0) return false;
    bool removed = false;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      std::error_code remove_error;
      std::filesystem::remove_all(e.path, remove_error);
      removed = !remove_error;
    }
    ::close(fd);
    return removed;
  });
}

std::uint64_t sim_cache_max_bytes() { return io::cache_max_bytes_from_environment("ES_SIM_CACHE_MAX_GB", 24); }

std::filesystem::path materialize_sim_twin(const SequenceRef& sequence, const std::filesystem::path& sim_cache_dir) {
  // Read first, so that a bad bound is an input error before any render.
  const std::uint64_t max_bytes = sim_cache_max_bytes();
  // The version is in the name: a change of the simulator renders anew rather than reusing old output.
  const std::filesystem::path dir =
      sim_cache_dir / (sequence.name + "-" + sha256_hex(sequence_identity(sequence).dump() + es_version()).substr(0, 16));
  const std::filesystem::path done = dir / "rendered";
  if (std::filesystem::exists(done)) {
    std::error_code touch_error;  // a read-only cache still serves
    std::filesystem::last_write_time(done, std::filesystem::file_time_type::clock::now(), touch_error);
    return dir;
  }
  std::filesystem::create_directories(dir);
  // Parallel workers wanting the same twin: one renders, the others wait for it.
  const int fd = ::open((dir / "lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + (dir / "lock").string());
  // Closed (and so unlocked) on every way out: a failed flock or a failed render.
  const std::unique_ptr<int, void (*)(int*)> lock(new int(fd), [](int* p) {
    ::close(*p);
    delete p;
  });
  if (::flock(fd, LOCK_EX) != 0) throw std::runtime_error("cannot lock " + (dir / "lock").string());
  if (!std::filesystem::exists(done)) {
    const std::optional<double> duration =
        sequence.sim_duration_s > 0 ? std::optional<double>(sequence.sim_duration_s) : std::nullopt;
    const sim::SimConfig config = sim::load_sim_config(sequence.path, std::nullopt, duration);
    sim::render_sequence(config, dir);
    write_file_atomic(done, sequence.path.string() + "\n");
    // A new twin is what makes the cache grow: make room behind it (this one's lock is ours, so the
    // bound never takes it; it is `keep` anyway).
    prune_sim_cache(sim_cache_dir, dir, max_bytes);
  }
  return dir;
}

namespace {

RunOutcome run_pipeline(const io::Catalog& catalog, const std::filesystem::path& sim_cache_dir, const RunSpec& run,
                        RunContext& context) {
  RunOutcome outcome;
  const std::filesystem::path dir = run.sequence.source == SequenceSource::sim
                                        ? materialize_sim_twin(run.sequence, sim_cache_dir)
                                        : run.sequence.path;
  const vio::VioInput input = vio::load_run(resolve_run(catalog, run), dir, true);
  const io::Sequence& sequence = input.sequence;
  context.log << "sequence " << dir.string() << ": " << sequence.imu.size() << " IMU samples, "
              << sequence.groundtruth.size() << " ground-truth poses\n";
  vio::RunOptions options;  // the draw (grid.hpp): the frame clock's offset, or the first image
  options.frame_clock_offset = run.draw_offset_ns;
  options.first_image = run.draw;
  if (run.draw > 0) context.log << "draw " << run.draw << ": frame clock +" << run.draw_offset_ns << " ns\n";
  const vio::VioRunResult result = vio::run(input, options);  // the events stream from the file as frames need them
  context.log << "estimator: " << result.stats.events << " events, " << result.stats.frames << " frames, " << result.stats.keyframes << " keyframes, "
              << "initialized at " << result.stats.initialized_at_s << " s, " << result.stats.reinitializations
              << " reinitializations, real-time factor " << result.stats.realtime_factor << "\n";
  for (const auto& failure : result.stats.failures) context.log << "estimator failure: " << failure << "\n";
  outcome.trajectory = result.camera_trajectory;
  outcome.metrics["frames"] = static_cast<double>(result.stats.frames);
  outcome.metrics["reinitializations"] = result.stats.reinitializations;
  if (result.camera_trajectory.empty()) {
    outcome.reason = "no initialization" + (result.stats.failures.empty() ? std::string() : ": " + result.stats.failures.back());
    return outcome;
  }
  try {
    const eval::EvalOptions eval_options = eval::options_from_catalog(catalog);
    const eval::EvalResult scores = eval::evaluate(sequence.groundtruth, result.camera_trajectory, eval_options);
    // The series of the run's figures (report.html draws them from it).
    eval::PlotInfo plot = eval::plot_info_named(run.sequence.name, catalog);
    plot.restarts = eval::restarts_from_failures(result.stats.failures, "the estimator's failures");
    write_file_atomic(context.run_dir / "plot.json",
                      eval::plot_series(sequence.groundtruth, result.camera_trajectory, eval_options, plot).dump() + "\n");
    outcome.evaluation = eval::to_json(scores);
    outcome.metrics[kPositionMetric] = scores.mean_position_error_pct;
    outcome.metrics[kYawMetric] = scores.mean_yaw_error_deg_per_m;
    outcome.metrics["ate_rmse_m"] = scores.ate_rmse_m;
    outcome.metrics["trajectory_length_m"] = scores.trajectory_length_m;
    outcome.metrics["matched_poses"] = scores.matched_poses;
    outcome.metrics["initialized_at_s"] = result.stats.initialized_at_s;
    outcome.ok = true;
  } catch (const eval::EvalError& e) {
    outcome.reason = std::string("evaluation: ") + e.what();
  }
  return outcome;
}

}  // namespace

RunFunction make_pipeline_run(const io::Catalog& catalog, const std::filesystem::path& sim_cache_dir) {
  return [catalog, sim_cache_dir](const RunSpec& run, RunContext& context) {
    return run_pipeline(catalog, sim_cache_dir, run, context);
  };
}

}  // namespace es::sweep
