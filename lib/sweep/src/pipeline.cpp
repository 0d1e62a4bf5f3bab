#include "es/sweep/pipeline.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "es/core/atomic_file.hpp"
#include "es/core/paths.hpp"
#include "es/sweep/results.hpp"
#include "es/sweep/sha256.hpp"

#include "es/accumulator/frame_generator.hpp"
#include "es/accumulator/settings.hpp"
#include "es/eval/evaluate.hpp"
#include "es/io/sequence.hpp"
#include "es/vio/frame_sources.hpp"
#include "es/vio/run.hpp"
#include "es/sim/config.hpp"
#include "es/sim/simulate.hpp"

namespace es::sweep {

std::filesystem::path default_sim_cache_dir() { return user_cache_dir() / "sim"; }

std::filesystem::path materialize_sim_twin(const SequenceRef& sequence, const std::filesystem::path& sim_cache_dir) {
  // The version is in the name: a change of the simulator renders anew rather than reusing old output.
  const std::filesystem::path dir =
      sim_cache_dir / (sequence.name + "-" + sha256_hex(sequence_identity(sequence).dump() + es_version()).substr(0, 16));
  const std::filesystem::path done = dir / "rendered";
  if (std::filesystem::exists(done)) return dir;
  std::filesystem::create_directories(dir);
  // Parallel workers wanting the same twin: one renders, the others wait for it.
  const int fd = ::open((dir / "lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0 || ::flock(fd, LOCK_EX) != 0) throw std::runtime_error("cannot lock " + (dir / "lock").string());
  if (!std::filesystem::exists(done)) {
    const std::optional<double> duration =
        sequence.sim_duration_s > 0 ? std::optional<double>(sequence.sim_duration_s) : std::nullopt;
    const sim::SimConfig config = sim::load_sim_config(sequence.path, std::nullopt, duration);
    sim::write_sequence(config, sim::simulate(config), dir);
    write_file_atomic(done, sequence.path.string() + "\n");
  }
  ::close(fd);
  return dir;
}

namespace {

RunOutcome run_pipeline(const io::Catalog& catalog, const std::filesystem::path& sim_cache_dir, const RunSpec& run,
                        RunContext& context) {
  RunOutcome outcome;
  const std::filesystem::path dir = run.sequence.source == SequenceSource::sim
                                        ? materialize_sim_twin(run.sequence, sim_cache_dir)
                                        : run.sequence.path;
  const io::SensorInfo& sensor = catalog.sensor(run.sequence.sensor);
  io::ReadOptions read;
  read.width = sensor.width;
  read.height = sensor.height;
  read.topics = sensor.topics;
  read.require_events = read.require_imu = read.require_groundtruth = true;
  const io::Sequence sequence = io::read_sequence(dir, read);
  context.log << "sequence " << dir.string() << ": " << sequence.events.size() << " events, " << sequence.imu.size()
              << " IMU samples, " << sequence.groundtruth.size() << " ground-truth poses\n";

  const std::string settings_file = (context.run_dir / "settings.yaml").string();
  const accumulator::AccumulatorSettings accumulator_settings = accumulator::settings_from_yaml(
      json_to_yaml(run.settings.at("accumulator")), settings_file, accumulator::AccumulatorSettings{});
  const vio::VioConfig vio_config =
      vio::make_vio_config(catalog, run.sequence.sensor, json_to_yaml(run.settings.at("vio")), settings_file);

  accumulator::FrameGenerator frames(accumulator_settings, sequence.events, sequence.width, sequence.height);
  const vio::FrameSource source = vio::event_frame_source(frames);
  const vio::VioRunResult result = vio::run_vio(vio_config, source, sequence.imu);
  context.log << "estimator: " << result.stats.frames << " frames, " << result.stats.keyframes << " keyframes, "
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
    const eval::EvalResult scores =
        eval::evaluate(sequence.groundtruth, result.camera_trajectory, eval::options_from_catalog(catalog));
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
