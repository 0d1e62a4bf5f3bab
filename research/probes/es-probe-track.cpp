// es-probe-track: the truth-free yardstick of the front end on event frames. For each case of
// configs/realism.yaml (a real ECD window of the shared data and the twin of the same scene at the
// same recording time, as es-realism builds them), consecutive event frames of N events each (the
// sequence's Table 2 event_window_size, Table 2's accumulator) are built from the real events and
// from the twin's, and es-vio's own FeatureTracker (the --vio settings over the catalog's `events:`
// map) detects corners in the first frame of each pair and KLT-tracks them into the second:
//   forward        the share of corners forward KLT finds
//   backward px    how far the backward pass comes home (median, 90 %), of those found both ways
//   pass check     the share of corners within the backward check's bound (flow_back_max_px)
//   KLT error      forward KLT's `err` (mean absolute window difference, 0-255; median, 90 %)
//   kept           the share of corners in the tracker's output (every check passed), and the
//                  backward distance of those (90 %)
//   flow px        median forward displacement: how far the scene moves between the two frames
//   flow px per content ms   per pair, that median over the difference of the two frames' mean
//                  event times (the instants es-vio stamps them with); its median over the pairs
// The samples span 5-106 ms, less than es-vio's 33 ms frame period allows for more than a pair or
// two, so frames are consecutive by number: the pair starting at event s is [s, s + N) and
// [s + N, s + 2N), for s from the window's end less 2N back to 0 in steps of --step events
// (default N / 4: pairs overlap one another, each pair's two frames do not). With --shared F the
// second frame starts F N events earlier, [s + (1 - F) N, s + (2 - F) N): it shows F N of the first
// frame's events again, as time_and_number frames do when fewer than N events arrive in a frame
// period; the first frames stay the same, so runs at different F compare pair by pair. The flow
// per content ms then says whether KLT still measures the scene's motion, or is held back by the
// shared events, which stand at the same pixels in both frames (the median of flow magnitudes
// reads small flows a little high from the noise, against that). The twin's window is its last
// (sample size) events before the real window's end in twin time. No IMU: KLT starts from the
// corners' own places. The last two rows pool every window's tracks.
// Usage: es-probe-track [--cases FILE] [--only a,b] [--vio FILE] [--step N] [--shared F]
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "quantile.hpp"
#include "es/accumulator/frame_generator.hpp"
#include "es/core/cli.hpp"
#include "es/core/tool.hpp"
#include "es/core/paths.hpp"
#include "es/io/catalog.hpp"
#include "es/io/sequence.hpp"
#include "es/realism/realism.hpp"
#include "es/vio/feature_tracker.hpp"
#include "es/vio/run.hpp"

namespace {

struct TrackFigures {
  int pairs = 0;
  std::size_t corners = 0, forward = 0, pass_check = 0, kept = 0;
  std::vector<double> backward_px, kept_backward_px, klt_error, flow_px, frame_ms;
  std::vector<double> flow_px_per_ms;  ///< per pair: median flow over the frames' content-time difference

  void add(const TrackFigures& o) {
    pairs += o.pairs, corners += o.corners, forward += o.forward, pass_check += o.pass_check, kept += o.kept;
    for (auto [to, from] : {std::pair{&backward_px, &o.backward_px}, {&kept_backward_px, &o.kept_backward_px},
                            {&klt_error, &o.klt_error}, {&flow_px, &o.flow_px}, {&frame_ms, &o.frame_ms},
                            {&flow_px_per_ms, &o.flow_px_per_ms}})
      to->insert(to->end(), from->begin(), from->end());
  }
};

// The pairs of N-event frames of `events` (time order), tracked with a fresh tracker each; the
// second frame of a pair holds the newest `shared` events of the first (0: consecutive frames).
// The first frames are the same whatever `shared` is, so that runs with different shares compare
// pair by pair.
TrackFigures track_pairs(const es::Events& events, std::size_t n, std::size_t shared, std::size_t step,
                         const es::accumulator::AccumulatorSettings& settings, const es::PinholeRadtan& camera,
                         const es::vio::TrackerOptions& options) {
  TrackFigures f;
  if (events.size() < 2 * n) return f;
  for (std::size_t start = events.size() - 2 * n;; start -= step) {
    const es::Event* a = events.data() + start;
    const es::Event* b = a + (n - shared);
    es::vio::FeatureTracker tracker(camera, options);
    tracker.track(a[n - 1].t, es::realism::accumulated_frame(settings, a, a + n));
    tracker.track(b[n - 1].t, es::realism::accumulated_frame(settings, b, b + n));
    ++f.pairs;
    f.frame_ms.push_back(1e-6 * static_cast<double>(a[n - 1].t - a[0].t));
    f.frame_ms.push_back(1e-6 * static_cast<double>(b[n - 1].t - b[0].t));
    std::vector<double> pair_flow;
    for (const auto& r : tracker.last_klt_records()) {
      ++f.corners;
      if (!r.found) continue;
      ++f.forward;
      f.klt_error.push_back(r.klt_error);
      pair_flow.push_back((r.to - r.from).norm());
      if (std::isfinite(r.backward_px)) f.backward_px.push_back(r.backward_px);
      f.pass_check += std::isfinite(r.backward_px) && r.backward_px <= options.flow_back_max_px;
      f.kept += r.kept;
      if (r.kept && std::isfinite(r.backward_px)) f.kept_backward_px.push_back(r.backward_px);
    }
    // The frames' content times, as es-vio stamps them (accumulator::Frame::content_t).
    const double content_ms = 1e-6 * static_cast<double>(es::accumulator::mean_event_time(b, b + n, 0) -
                                                         es::accumulator::mean_event_time(a, a + n, 0));
    if (!pair_flow.empty() && content_ms > 0) f.flow_px_per_ms.push_back(es::probe::quantile(pair_flow, 0.5) / content_ms);
    f.flow_px.insert(f.flow_px.end(), pair_flow.begin(), pair_flow.end());
    if (start < step) break;
  }
  return f;
}

void print_row(const char* which, const TrackFigures& f) {
  using es::probe::quantile;
  const double c = f.corners > 0 ? 100.0 / static_cast<double>(f.corners) : 0.0;
  std::printf("| %s | %d | %.2f | %zu | %.1f | %.3f | %.3f | %.1f | %.2f | %.2f | %.1f | %.3f | %.2f | %.4f |\n", which, f.pairs,
              quantile(f.frame_ms, 0.5), f.corners, c * static_cast<double>(f.forward), quantile(f.backward_px, 0.5),
              quantile(f.backward_px, 0.9), c * static_cast<double>(f.pass_check), quantile(f.klt_error, 0.5),
              quantile(f.klt_error, 0.9), c * static_cast<double>(f.kept), quantile(f.kept_backward_px, 0.9),
              quantile(f.flow_px, 0.5), quantile(f.flow_px_per_ms, 0.5));
}

}  // namespace

int main(int argc, char** argv) {
  return es::run_tool("es-probe-track", [&] {
    CLI::App app{"Forward-backward KLT error of es-vio's tracker on consecutive event frames, real beside twin"};
    std::string cases_path = (es::configs_dir() / "realism.yaml").string(), only, vio_file;
    std::size_t step = 0;
    double shared_fraction = 0;
    es::add_realism_case_flags(app, cases_path, only);
    app.add_option("--vio", vio_file, "YAML with estimator settings (VINS-Mono names) over the events: map");
    app.add_option("--step", step, "events between the ends of successive pairs (default N / 4)");
    app.add_option("--shared", shared_fraction,
                   "share of the first frame's events the second frame also shows, as time_and_number frames do "
                   "when fewer than N events arrive in a frame period (default 0)")
        ->check(CLI::Range(0.0, 0.9));
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;
    const es::realism::RealismCases cases = es::realism::load_realism_cases(cases_path);
    const es::io::Catalog catalog = es::io::Catalog::load_default();
    std::printf("| window | pairs | frame ms | corners | forward %% | backward px median | 90 %% | pass check %% | "
                "KLT error median | 90 %% | kept %% | kept backward 90 %% | flow px | flow px per content ms |\n"
                "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    TrackFigures all_real, all_twin;
    for (const auto& which : es::realism::selected_cases(cases, only)) {
      const es::vio::RunSettings settings = es::vio::resolve(
          catalog, which.sequence, es::vio::overrides_from_files(es::vio::FrameKind::events, "", vio_file));
      const es::vio::TrackerOptions& options = settings.vio.tracker;
      const std::size_t n = static_cast<std::size_t>(settings.accumulator.event_window_size);
      const std::size_t pair_step = step > 0 ? step : std::max<std::size_t>(1, n / 4);
      const auto shared = static_cast<std::size_t>(std::lround(shared_fraction * static_cast<double>(n)));
      const es::Events real = es::realism::load_real_sample(cases, which);
      const double twin_time_s = es::to_seconds(real.back().t) + which.recording_to_twin_s;
      const es::realism::TwinSpan twin = es::realism::render_twin_span(cases, which, twin_time_s);
      const std::size_t m = std::min(real.size(), twin.events.size());
      const es::Events twin_window(twin.events.end() - static_cast<std::ptrdiff_t>(m), twin.events.end());
      // Each through its own camera: the sample's calib.txt, the twin's configuration.
      const es::PinholeRadtan real_camera =
          es::io::read_calib(*es::shared_dir() / "ecd_event_samples" / which.sample / "calib.txt", 240, 180);
      const TrackFigures r = track_pairs(real, n, shared, pair_step, settings.accumulator, real_camera, options);
      const TrackFigures t = track_pairs(twin_window, n, shared, pair_step, settings.accumulator, twin.config.camera, options);
      char label[160];
      std::snprintf(label, sizeof label, "real %s (N %zu, %s)", which.sample.c_str(), n, which.sequence.c_str());
      print_row(label, r);
      std::snprintf(label, sizeof label, "twin %s at %.3f s", twin.config.name.c_str(), twin_time_s);
      print_row(label, t);
      all_real.add(r);
      all_twin.add(t);
    }
    print_row("real, all windows", all_real);
    print_row("twin, all windows", all_twin);
    return 0;
  });
}
