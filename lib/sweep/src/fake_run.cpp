#include "es/sweep/fake_run.hpp"

#include <cmath>

#include "es/sweep/results.hpp"
#include "es/sweep/sha256.hpp"

namespace es::sweep {
namespace {

/// A standard normal number that is a pure function of `material` (Box-Muller on two 53-bit
/// uniforms of its SHA-256): the fake's noise is reproducible per (sequence, cell, draw).
double normal_of(const std::string& material) {
  const std::string digest = sha256_hex(material);
  const double u1 = (static_cast<double>(std::stoull(digest.substr(0, 13), nullptr, 16)) + 0.5) * 0x1.0p-52;
  const double u2 = static_cast<double>(std::stoull(digest.substr(13, 13), nullptr, 16)) * 0x1.0p-52;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

double setting_or(const nlohmann::json& section, const char* key, double fallback) {
  return section.contains(key) && section.at(key).is_number() ? section.at(key).get<double>() : fallback;
}

}  // namespace

RunOutcome fake_run(const RunSpec& run, RunContext& context) {
  const nlohmann::json& accumulator = run.settings.at("accumulator");
  const double contribution = setting_or(accumulator, "event_contribution", 0.2);
  const double window = setting_or(accumulator, "event_window_size", 10000);
  context.log << "fake run: contribution " << contribution << ", window " << window << "\n";
  RunOutcome outcome;
  // Settings are validated at plan time, so the fake fails on a valid but saturating value.
  if (contribution <= 0 || contribution >= 0.9) {
    outcome.reason = "no initialization (fake: event_contribution <= 0 or >= 0.9)";
    return outcome;
  }
  // A bowl with its minimum at the paper's typical setting, plus a small per-sequence offset from
  // the run key's sequence part, so "best" is well defined and sequences differ.
  const std::string digest = sha256_hex(run.sequence.name);
  const double offset = static_cast<double>(std::stoul(digest.substr(0, 4), nullptr, 16)) / 65535.0 * 0.1;
  double position = 0.2 + offset + std::abs(std::log(contribution / 0.2)) + std::abs(window - 10000) / 1e5;
  // The draws' noise (grid key fake:), a function of the draw's offset: another draw_seed, other noise.
  if (run.settings.contains("fake")) {
    const std::string draw = run.sequence.name + "/" + std::to_string(run.draw_offset_ns);
    const std::string cell = run.settings.at("accumulator").dump() + run.settings.at("vio").dump();
    position *= std::exp(run.settings.at("fake").at("noise").get<double>() * normal_of(draw + "/" + cell) +
                         run.settings.at("fake").at("common_noise").get<double>() * normal_of(draw));
  }
  outcome.ok = true;
  outcome.metrics[kPositionMetric] = position;
  outcome.metrics[kYawMetric] = position / 4;
  outcome.trajectory.push_back({0, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()});
  outcome.trajectory.push_back({kNanosecondsPerSecond, Eigen::Vector3d(position, 0, 0), Eigen::Quaterniond::Identity()});
  outcome.evaluation = outcome.metrics;
  return outcome;
}

}  // namespace es::sweep
