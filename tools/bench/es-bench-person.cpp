// es-bench-person: which of the front end's tracks lie on what moves on its own (the person of the
// dynamic twins), measured offline against the twin's truth: es-vio's run on SEQ_DIR, and for each
// frame a ray cast of the twin's scene (--config, the es-sim configuration that rendered SEQ_DIR,
// from its start) at the true camera pose tells which features, and which tracks the epipolar and
// the static-scene checks dropped, lie within 2 px of a moving body. The estimator never sees this truth. Nothing is asserted.
//   es-bench-person SEQ_DIR --config configs/sim/dynamic_6dof.yaml [--frames events|images] [--seconds S] [--bin S]
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "es/core/cli.hpp"
#include "es/core/tool.hpp"
#include "es/io/catalog.hpp"
#include "es/sim/config.hpp"
#include "es/sim/renderer.hpp"
#include "es/sim/simulate.hpp"
#include "es/vio/run.hpp"

namespace {

struct Bin {
  int frames = 0;
  double features = 0, on_body = 0;          // features handed to the estimator
  double tracked = 0, tracked_on_body = 0;   // of them, continued tracks
  double rejected = 0, rejected_on_body = 0;  // dropped by the epipolar check
  double moving = 0, moving_on_body = 0;      // dropped by the static-scene check
  double frames_body_majority = 0;            // frames with more than half their features on a body
  double speed = 0, turn = 0;                 // true camera speed m/s and rate rad/s
};

}  // namespace

int main(int argc, char** argv) {
  return es::run_tool("es-bench-person", [&] {
    CLI::App app{"Counts the tracks on the twin's moving bodies, and those the epipolar check drops"};
    std::string sequence_dir, config_file, vio_file, frames_kind = "events";
    double seconds = 0, bin_s = 2;
    app.add_option("SEQ_DIR", sequence_dir, "a twin rendered by es-sim from --config, from its start")->required();
    app.add_option("--config", config_file, "the es-sim configuration of the twin")->required();
    app.add_option("--frames", frames_kind, "events (accumulated) or images")->check(CLI::IsMember({"events", "images"}));
    app.add_option("--vio", vio_file, "YAML with estimator settings (VINS-Mono names)");
    app.add_option("--seconds", seconds, "only the first S seconds of frames (default: all)");
    app.add_option("--bin", bin_s, "seconds per printed row");
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;
    const es::io::Catalog catalog = es::io::Catalog::load_default();
    const es::vio::RunSettings settings =
        es::vio::resolve(catalog, es::vio::sequence_for_directory(catalog, sequence_dir),
                         es::vio::overrides_from_files(es::vio::parse_frame_kind(frames_kind, "--frames"), "", vio_file));

    const es::sim::SimConfig config = es::sim::load_sim_config(config_file);
    const auto built = es::sim::build_scene(config.scene, es::sim::stream_seed(config.seed, 1));
    const es::sim::Motion motion = es::sim::make_motion(config, built);
    const es::sim::Renderer renderer(config.camera, built.scene);
    const int w = config.camera.width, h = config.camera.height;

    std::vector<Bin> bins;
    // The static-scene check's distance from where a static point could be (px), and its excess
    // over the allowance, for tracks on a body and off it.
    std::vector<double> off[2], excess[2];
    es::vio::RunOptions options;
    options.max_seconds = seconds;
    options.track_observer = [&](const es::vio::FeatureFrame& features, const es::vio::FeatureTracker& tracker) {
      const double t = es::to_seconds(features.t);
      const auto state = motion.state(t);
      es::sim::Renderer::Frame frame;
      renderer.prepare(state.R, state.p, frame, t + config.start_s);
      auto on_body = [&](const Eigen::Vector2d& pixel) {
        const int cx = static_cast<int>(std::lround(pixel.x())), cy = static_cast<int>(std::lround(pixel.y()));
        for (int y = cy - 2; y <= cy + 2; ++y)
          for (int x = cx - 2; x <= cx + 2; ++x) {
            if (x < 0 || y < 0 || x >= w || y >= h) continue;
            std::uint8_t surface = es::sim::Renderer::kNoSurface;
            renderer.shade(frame, renderer.tile_mask(frame, renderer.tile_of(x, y)), x, y, surface);
            if (surface != es::sim::Renderer::kNoSurface && built.scene.rects[surface].body >= 0) return true;
          }
        return false;
      };
      const auto k = static_cast<std::size_t>(t / bin_s);
      if (bins.size() <= k) bins.resize(k + 1);
      Bin& b = bins[k];
      ++b.frames;
      int body = 0;
      for (const auto& f : features.features) {
        const bool moving = on_body(f.pixel);
        body += moving;
        b.features += 1;
        b.on_body += moving;
        if (f.track_length > 1) {
          b.tracked += 1;
          b.tracked_on_body += moving;
        }
      }
      if (2 * body > static_cast<int>(features.features.size())) b.frames_body_majority += 1;
      for (const Eigen::Vector2d& p : tracker.last_epipolar_rejects()) {
        b.rejected += 1;
        b.rejected_on_body += on_body(p);
      }
      for (const Eigen::Vector2d& p : tracker.last_static_rejects()) {
        b.moving += 1;
        b.moving_on_body += on_body(p);
      }
      for (const auto& check : tracker.last_static_checks()) {
        const int k_body = on_body(check.pixel) ? 1 : 0;
        off[k_body].push_back(check.off_px);
        excess[k_body].push_back(check.off_px - check.allowed_px);
      }
      b.speed += state.v.norm();
      b.turn += state.omega_cam().norm();
    };
    const es::vio::VioRunResult result = es::vio::run(es::vio::load_run(settings, sequence_dir), options);

    std::cout << sequence_dir << " (" << frames_kind << "), per frame; 'body' = within 2 px of a moving body\n";
    std::cout << "   t (s)  features  body %  tracked  body %  epipolar  body %    static  body %  keep-body %  keep-static %  body-majority frames  speed m/s  turn rad/s\n";
    Bin all;
    auto row = [](const std::string& label, const Bin& b) {
      const double n = b.frames > 0 ? b.frames : 1;
      auto pct = [](double a, double c) { return c > 0 ? 100.0 * a / c : 0.0; };
      // Of the tracks the two checks saw (kept + dropped), the share kept, on a body and off it.
      const double body_in = b.tracked_on_body + b.rejected_on_body + b.moving_on_body;
      const double static_in = (b.tracked - b.tracked_on_body) + (b.rejected - b.rejected_on_body) +
                               (b.moving - b.moving_on_body);
      std::cout << std::fixed << std::setprecision(1) << std::setw(8) << label << std::setw(10) << b.features / n
                << std::setw(8) << pct(b.on_body, b.features) << std::setw(9) << b.tracked / n << std::setw(8)
                << pct(b.tracked_on_body, b.tracked) << std::setw(10) << std::setprecision(2) << b.rejected / n
                << std::setprecision(1) << std::setw(8) << pct(b.rejected_on_body, b.rejected) << std::setprecision(2)
                << std::setw(10) << b.moving / n << std::setprecision(1) << std::setw(8) << pct(b.moving_on_body, b.moving)
                << std::setw(13)
                << pct(b.tracked_on_body, body_in) << std::setw(15) << pct(b.tracked - b.tracked_on_body, static_in)
                << std::setw(22) << b.frames_body_majority << std::setprecision(3) << std::setw(11) << b.speed / n
                << std::setw(12) << b.turn / n << "\n";
    };
    for (std::size_t k = 0; k < bins.size(); ++k) {
      row(std::to_string(static_cast<int>(k * bin_s)), bins[k]);
      const Bin& b = bins[k];
      all.frames += b.frames;
      all.features += b.features, all.on_body += b.on_body, all.tracked += b.tracked;
      all.tracked_on_body += b.tracked_on_body, all.rejected += b.rejected, all.rejected_on_body += b.rejected_on_body;
      all.moving += b.moving, all.moving_on_body += b.moving_on_body;
      all.frames_body_majority += b.frames_body_majority, all.speed += b.speed, all.turn += b.turn;
    }
    row("all", all);
    auto quantile = [](std::vector<double> v, double q) {
      if (v.empty()) return 0.0;
      std::sort(v.begin(), v.end());
      return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
    };
    for (int k_body = 0; k_body < 2; ++k_body) {
      std::cout << std::setprecision(2) << (k_body ? "static-scene check, on a body: " : "static-scene check, static:    ")
                << off[k_body].size() << " checks, off px median " << quantile(off[k_body], 0.5) << ", 90 % "
                << quantile(off[k_body], 0.9) << ", 99 % " << quantile(off[k_body], 0.99) << "; excess over allowance median "
                << quantile(excess[k_body], 0.5) << ", 90 % " << quantile(excess[k_body], 0.9) << "\n";
    }
    std::cout << "reinitializations " << result.stats.reinitializations << ", initialized at "
              << result.stats.initialized_at_s << " s\n";
    return 0;
  });
}
