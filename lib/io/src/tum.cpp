#include "es/io/tum.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "es/core/atomic_file.hpp"
#include "es/core/text_file.hpp"

namespace es::io {

namespace {

Trajectory tum_table(TextFile& file, bool normalized) {
  Trajectory trajectory;
  std::string_view line;
  std::size_t number = 0;
  static constexpr const char* kNames[] = {"t", "px", "py", "pz", "qx", "qy", "qz", "qw"};
  while (file.next(line, number)) {
    FieldLine f(file.path(), number, line, 8, "'t px py pz qx qy qz qw'");
    StampedPose pose;
    pose.t = f.seconds(0, kNames[0]);
    double v[7];
    for (std::size_t i = 0; i < 7; ++i) v[i] = f.number(i + 1, kNames[i + 1]);
    pose.p = Eigen::Vector3d(v[0], v[1], v[2]);
    pose.q = Eigen::Quaterniond(v[6], v[3], v[4], v[5]);
    const double norm = pose.q.norm();
    if (std::abs(norm - 1.0) > 1e-2) f.fail_line("a unit quaternion 'qx qy qz qw' (norm " + std::to_string(norm) + ")");
    if (normalized) pose.q.normalize();
    if (!trajectory.empty() && pose.t < trajectory.back().t) {
      f.fail(0, "a time not before the previous line's " + format_seconds(trajectory.back().t));
    }
    trajectory.push_back(pose);
  }
  return trajectory;
}

}  // namespace

Trajectory read_tum(const std::filesystem::path& path, bool normalized) {
  TextFile file(path.string());
  return tum_table(file, normalized);
}

Trajectory parse_tum_text(std::string name, std::string text, bool normalized) {
  TextFile file(std::move(name), std::move(text));
  return tum_table(file, normalized);
}

std::string format_tum(const Trajectory& trajectory, bool header, bool exact) {
  std::string out = header ? "# timestamp tx ty tz qx qy qz qw\n" : "";
  char buffer[256];
  for (const auto& pose : trajectory) {
    if (exact) {
      out += format_seconds(pose.t);
      for (double v : {pose.p.x(), pose.p.y(), pose.p.z(), pose.q.x(), pose.q.y(), pose.q.z(), pose.q.w()}) {
        out.push_back(' ');
        const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
        out.append(buffer, result.ptr);
      }
      out.push_back('\n');
      continue;
    }
    std::snprintf(buffer, sizeof buffer, "%s %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", format_seconds(pose.t).c_str(),
                  pose.p.x(), pose.p.y(), pose.p.z(), pose.q.x(), pose.q.y(), pose.q.z(), pose.q.w());
    out += buffer;
  }
  return out;
}

void write_tum(const std::filesystem::path& path, const Trajectory& trajectory, bool exact) {
  write_file_atomic(path, format_tum(trajectory, true, exact));
}

}  // namespace es::io
