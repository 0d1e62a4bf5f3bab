#include "es/sweep/run.hpp"

#include <chrono>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "es/core/atomic_file.hpp"
#include "es/io/tum.hpp"

namespace es::sweep {

using nlohmann::json;

json to_json(const RunRecord& record) {
  return {{"key", record.key},         {"id", record.id},           {"status", record.status},
          {"reason", record.reason},   {"metrics", record.metrics}, {"wall_s", record.wall_s}};
}

std::optional<RunRecord> read_record(const std::filesystem::path& dir, const std::string& key) {
  std::ifstream in(dir / "result.json");
  if (!in) return std::nullopt;
  try {
    const json j = json::parse(in);
    RunRecord record;
    record.key = j.at("key").get<std::string>();
    if (record.key != key) return std::nullopt;
    record.id = j.at("id").get<std::string>();
    record.status = j.at("status").get<std::string>();
    record.reason = j.at("reason").get<std::string>();
    record.metrics = j.at("metrics").get<std::map<std::string, double>>();
    record.wall_s = j.at("wall_s").get<double>();
    return record;
  } catch (const json::exception&) {
    return std::nullopt;  // result.json is written atomically; a foreign or corrupt one means "run again"
  }
}

void write_record(const std::filesystem::path& dir, const RunRecord& record) {
  write_file_atomic(dir / "result.json", to_json(record).dump(1) + "\n");
}

RunRecord run_one(const RunSpec& run, const std::filesystem::path& dir, const RunFunction& function) {
  std::filesystem::create_directories(dir);
  YAML::Emitter settings;
  settings << json_to_yaml(run.settings);
  write_file_atomic(dir / "settings.yaml", std::string(settings.c_str()) + "\n");

  RunRecord record;
  record.key = run.key;
  record.id = run.id;
  std::ofstream log(dir / "log.txt", std::ios::app);
  log << "run " << run.id << " (" << run.sequence.name << ")\n";
  const auto start = std::chrono::steady_clock::now();
  try {
    RunContext context{dir, log};
    RunOutcome outcome = function(run, context);
    if (!outcome.trajectory.empty()) io::write_tum(dir / "trajectory.txt", outcome.trajectory);
    if (!outcome.evaluation.is_null()) write_file_atomic(dir / "eval.json", outcome.evaluation.dump(1) + "\n");
    record.status = outcome.ok ? "ok" : "failed";
    record.reason = outcome.reason;
    record.metrics = outcome.metrics;
  } catch (const std::exception& e) {
    record.status = "failed";
    record.reason = e.what();
  }
  record.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  log << "status " << record.status << (record.reason.empty() ? "" : ": " + record.reason) << "\n";
  log.flush();
  write_record(dir, record);
  return record;
}

}  // namespace es::sweep
