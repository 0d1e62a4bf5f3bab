#include "es/sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "es/core/so3.hpp"

namespace es::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The DAVIS240C's optics: focal length (pixels) and the blur of its lens (Gaussian sigma, pixels).
constexpr double kFocalPx = 199.0;
constexpr double kLensBlurPx = 1.5;
// Shapes: the spacing of their grid on the wall (metres).
constexpr double kShapeSpacingM = 0.55;  // at distance_m 1.5, scaling with it
// The sheet of shapes: one cell for each kind of shape, 2.2 x 1.65 m at distance_m 1.5, a little
// larger than the view at the recordings' 1.6 m (1.9 x 1.45 m), which shows 11 shapes, none twice.
constexpr int kShapeColumns = 4, kShapeRows = 3;
// The shapes' grey (of 1) on paper of kShapePaper: from the real windows' events per active pixel
// (DEVELOPERS.md, "The realism report's region size").
constexpr double kShapePaper = 0.85, kShapeGreyLow = 0.35, kShapeGreyHigh = 0.45;
// Prints: the unsharp mask of the photographs (sigma in texels, amount).
constexpr double kPrintSharpenSigma = 3.0, kPrintSharpenAmount = 1.5;
// Photographic prints: their fine detail (sd of the image less its Gaussian blur of
// kPrintDetailSigma texels, grey levels of 255). The sharpened sample photographs give 13-58 (the
// poster's first eight: fur and foliage against fruit and sky), so some prints fired as solid
// patches and others not at all, where the real poster window shows edges spread over the whole
// view (DEVELOPERS.md, "The realism report's region size"). Not on the boxes' and desk's prints:
// there it costs CPU the boxes and dynamic twins do not have (their 60 s renders are at the 120 s
// target).
constexpr double kPrintDetailGrey = 30.0, kPrintDetailSigma = 4.0;
// Boxes: the size of the prints that cover their faces (metres).
constexpr double kBoxPrintM = 0.5;
// The boxes scene (ECD boxes_*): the blur of the lens as focused there (Gaussian sigma, pixels),
// and the contrast of the room's wall behind the boxes relative to the prints' (texture_contrast,
// 0.84 in configs/sim/boxes_*.yaml). The real boxes_translation window is active in lines on the
// boxes and the floor and sparse in the top quarter of the view (active share by image quarter,
// top row 17 5 11 2 %, bottom row 21 27 31 49 %); with the shared 1.5 px lens and a wall as
// contrasted as the prints the twin was active evenly (13-29 % in every quarter), too spread to
// connect into the real's networks of lines (DEVELOPERS.md, "The realism report's region size").
constexpr double kBoxesLensBlurPx = 0.8, kBoxesWallContrast = 0.5;
// The desk scene (ECD dynamic_*): the contrast of its room's wall relative to the prints', and the
// objects on the desk top (count per square metre, smallest and largest size in metres). The real
// dynamic_rotation window shows a plain wall and a plain desk with a few objects, the person, the
// monitor and the desk's edge as long continuous outlines (pixel-weighted region size 1,620 px);
// the twin's collage wall and its 150 speckles of 1-4 cm per square metre broke its view into
// fragments (156 px) and fired 1.9x the real's events per pixel of motion (DEVELOPERS.md, "The
// desk's wall and top").
constexpr double kDeskWallContrast = 0.1, kDeskObjectsPerM2 = 8.0, kDeskObjectMinM = 0.03, kDeskObjectMaxM = 0.12;
// The person's clothes: plain, one grey per body part with broad folds of +-kClothFoldGrey (of 1).
// The real dynamic_rotation window shows the seated person as an outline with a few folds inside;
// dressed in photographs the twin's person fired inside as much as at its outline (DEVELOPERS.md,
// "The desk's wall and top").
constexpr double kClothFoldGrey = 0.25;
using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

// Fractal value noise in [0, 1]: octaves of random grids upsampled bicubically.
cv::Mat1f fractal_noise(int w, int h, Rng& rng, double base_cells, int octaves, double persistence) {
  cv::Mat1f sum(h, w, 0.0f);
  double amplitude = 1.0, total = 0.0, cells = base_cells;
  for (int o = 0; o < octaves; ++o) {
    const int gw = std::max(2, static_cast<int>(cells)), gh = std::max(2, static_cast<int>(cells * h / w));
    cv::Mat1f grid(gh, gw);
    for (int y = 0; y < gh; ++y)
      for (int x = 0; x < gw; ++x) grid(y, x) = static_cast<float>(uniform(rng, 0, 1));
    cv::Mat1f up;
    cv::resize(grid, up, cv::Size(w, h), 0, 0, cv::INTER_CUBIC);
    sum += up * amplitude;
    total += amplitude;
    amplitude *= persistence;
    cells *= 2;
  }
  sum /= total;
  cv::Mat1f clipped;
  cv::min(cv::max(sum, 0.0), 1.0, clipped);
  return clipped;
}

// Random filled shapes (ellipses, rectangles, triangles, stars) in grey levels drawn from [lo, hi].
void draw_shapes(cv::Mat1b& image, Rng& rng, int count, double min_size, double max_size, double lo, double hi,
                 const cv::Rect& area) {
  for (int i = 0; i < count; ++i) {
    const cv::Point centre(static_cast<int>(uniform(rng, area.x, area.x + area.width)),
                           static_cast<int>(uniform(rng, area.y, area.y + area.height)));
    const double size = uniform(rng, min_size, max_size);
    const auto grey = cv::Scalar(uniform(rng, lo, hi) * 255);
    const int kind = static_cast<int>(uniform(rng, 0, 4));
    const double angle = uniform(rng, 0, 2 * kPi);
    if (kind == 0) {
      cv::ellipse(image, centre, cv::Size(static_cast<int>(size), static_cast<int>(size * uniform(rng, 0.4, 1.0))),
                  angle * 180 / kPi, 0, 360, grey, cv::FILLED, cv::LINE_AA);
      continue;
    }
    const int corners = kind == 1 ? 4 : kind == 2 ? 3 : 10;
    std::vector<cv::Point> polygon;
    for (int c = 0; c < corners; ++c) {
      const double a = angle + 2 * kPi * c / corners;
      const double r = (kind == 3 && c % 2 == 1) ? size * 0.45 : size;
      polygon.emplace_back(static_cast<int>(centre.x + r * std::cos(a)), static_cast<int>(centre.y + r * std::sin(a)));
    }
    cv::fillPoly(image, std::vector<std::vector<cv::Point>>{polygon}, grey, cv::LINE_AA);
  }
}

cv::Mat1f to_log(const cv::Mat1b& albedo8, double contrast) {
  cv::Mat1f albedo;
  albedo8.convertTo(albedo, CV_32F, 1.0 / 255.0, 0.0);
  cv::Mat1f log_image;
  cv::log(albedo + 0.03f, log_image);  // epsilon: black paper still reflects
  const float mean = static_cast<float>(cv::mean(log_image)[0]);
  return (log_image - mean) * contrast + mean;
}

cv::Mat1b noise_to_bytes(const cv::Mat1f& noise, double lo, double hi) {
  cv::Mat1b out;
  cv::Mat1f scaled = noise * (hi - lo) + lo;
  scaled.convertTo(out, CV_8U, 255.0);
  return out;
}

// The photographs of Debian's opencv-doc (samples/data, Apache-2.0 AND BSD-3-Clause), read when a
// scene is built; never part of the repository. $ES_PHOTO_DIR overrides the directory.
const char* const kPhotos[] = {"baboon.jpg", "fruits.jpg",  "building.jpg", "home.jpg",      "stuff.jpg",  "starry_night.jpg",
                               "messi5.jpg", "leuvenA.jpg", "aero1.jpg",    "board.jpg",     "graf1.png",  "smarties.png",
                               "butterfly.jpg", "orange.jpg", "apple.jpg", "HappyFish.jpg", "squirrel_cls.jpg"};
constexpr int kPhotoCount = static_cast<int>(sizeof kPhotos / sizeof kPhotos[0]);

std::filesystem::path photo_dir() {
  const char* env = std::getenv("ES_PHOTO_DIR");
  return env != nullptr && *env != '\0' ? std::filesystem::path(env) : std::filesystem::path("/usr/share/doc/opencv-doc/examples/data");
}

const cv::Mat1b& photo(int index) {
  static std::map<int, cv::Mat1b> cache;  // scenes are built single-threaded, before rendering
  auto found = cache.find(index);
  if (found != cache.end()) return found->second;
  const std::filesystem::path file = photo_dir() / kPhotos[index];
  cv::Mat1b image = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (image.empty()) {
    throw std::runtime_error("cannot read the photograph " + file.string() +
                             " (scenes use the sample images of Debian's opencv-doc: scripts/install-deps.sh installs it; "
                             "$ES_PHOTO_DIR points elsewhere)");
  }
  return cache.emplace(index, image).first->second;
}

// A random crop of a random photograph scaled to w x h (covering it, aspect kept). `crisp`
// (photographic prints): sharpened and its grey levels stretched to [lo, hi]; otherwise (prints on
// cardboard, carpets, walls) the photograph's own grey levels, lo and hi unused. A crisp print's
// fine detail is then brought to kPrintDetailGrey (equalize_print_detail).
cv::Mat1b photo_crop(Rng& rng, int w, int h, double lo, double hi, bool crisp) {
  const double max_zoom = 1.6;
  const cv::Mat1b& source = photo(static_cast<int>(uniform(rng, 0, kPhotoCount)) % kPhotoCount);
  const double cover = std::max(static_cast<double>(w) / source.cols, static_cast<double>(h) / source.rows);
  const double scale = cover * uniform(rng, 1.0, max_zoom);
  const double cw = w / scale, ch = h / scale;  // crop size in source pixels
  const cv::Rect2d crop(uniform(rng, 0, source.cols - cw), uniform(rng, 0, source.rows - ch), cw, ch);
  cv::Mat1b part = source(cv::Rect(static_cast<int>(crop.x), static_cast<int>(crop.y), std::max(1, static_cast<int>(cw)),
                                   std::max(1, static_cast<int>(ch))));
  cv::Mat1b out;
  cv::resize(part, out, cv::Size(w, h), 0, 0, scale > 1 ? cv::INTER_CUBIC : cv::INTER_AREA);
  if (uniform(rng, 0, 1) < 0.5) cv::flip(out, out, 1);
  if (!crisp) return out;
  // Photographic prints are crisper than the sample JPEGs: an unsharp mask brings their fine
  // detail (fur, foliage, brickwork) out as thin edges.
  cv::Mat1f soft, sharp;
  out.convertTo(sharp, CV_32F);
  cv::GaussianBlur(sharp, soft, cv::Size(0, 0), kPrintSharpenSigma);
  sharp = sharp + kPrintSharpenAmount * (sharp - soft);
  sharp.convertTo(out, CV_8U);
  double a = 0, b = 0;
  cv::minMaxLoc(out, &a, &b);
  out.convertTo(out, CV_8U, (hi - lo) * 255.0 / std::max(1.0, b - a), lo * 255.0 - a * (hi - lo) * 255.0 / std::max(1.0, b - a));
  equalize_print_detail(out, kPrintDetailGrey, kPrintDetailSigma);
  return out;
}

// A collage of photographs in a grid of cells of `cell` px over `image` (prints side by side);
// `crisp`, lo, hi as photo_crop's.
void photo_collage(cv::Mat1b& image, Rng& rng, int cell, double lo, double hi, bool crisp) {
  for (int y = 0; y < image.rows; y += cell) {
    for (int x = 0; x < image.cols; x += cell) {
      const int w = std::min(cell, image.cols - x), h = std::min(cell, image.rows - y);
      if (w < 4 || h < 4) continue;
      photo_crop(rng, w, h, lo, hi, crisp).copyTo(image(cv::Rect(x, y, w, h)));
    }
  }
}

struct Builder {
  const SceneSettings& settings;
  Rng rng;
  BuiltScene built;
  Eigen::Vector3d light_centre = Eigen::Vector3d::Zero();
  double light_sigma = 0.5;

  // Adds a textured rectangle; `log_texture` covers it, `shade` is a constant log offset.
  void add(const Eigen::Vector3d& corner, const Eigen::Vector3d& axis_u, const Eigen::Vector3d& axis_v, double extent_u,
           double extent_v, cv::Mat1f log_texture, double texel, double shade, bool two_sided, int body = -1) {
    Rect rect;
    rect.corner = corner;
    rect.axis_u = axis_u.normalized();
    rect.axis_v = axis_v.normalized();
    rect.normal = rect.axis_u.cross(rect.axis_v).normalized();
    rect.extent_u = extent_u;
    rect.extent_v = extent_v;
    rect.two_sided = two_sided;
    rect.body = body;
    log_texture += static_cast<float>(shade);
    if (settings.hdr) {
      // Light falling off from a spot: 1000x brighter at its centre than far away (log 1000 = 6.9).
      for (int y = 0; y < log_texture.rows; ++y) {
        for (int x = 0; x < log_texture.cols; ++x) {
          const Eigen::Vector3d point = corner + rect.axis_u * ((x + 0.5) * texel) + rect.axis_v * ((y + 0.5) * texel);
          const double r2 = (point - light_centre).squaredNorm();
          log_texture(y, x) += static_cast<float>(std::log(1000.0) * (std::exp(-r2 / (2 * light_sigma * light_sigma)) - 0.5));
        }
      }
    }
    rect.texture = static_cast<int>(built.scene.textures.size());
    built.scene.textures.push_back(make_texture(log_texture, texel));
    built.scene.rects.push_back(rect);
  }

  cv::Mat1f canvas_size(double extent_u, double extent_v, double texel, int& w, int& h) const {
    w = std::max(2, static_cast<int>(std::ceil(extent_u / texel)));
    h = std::max(2, static_cast<int>(std::ceil(extent_v / texel)));
    return cv::Mat1f(h, w, 0.0f);
  }

  // A vertical wall facing -y at y = wall_y, centred on x = 0, from z_low to z_high.
  void wall(double wall_y, double width, double z_low, double z_high, const cv::Mat1f& log_texture, double texel) {
    add(Eigen::Vector3d(-width / 2, wall_y, z_high), Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), width, z_high - z_low,
        log_texture, texel, 0.0, true);
  }

  // The lens: a Gaussian blur of kLensBlurPx pixels at the distance a surface is seen from,
  // applied in texture space (texels of `texel` metres).
  void lens_blur(cv::Mat1b& image, double distance, double texel) const {
    const double blur_px = settings.type == "boxes" ? kBoxesLensBlurPx : kLensBlurPx;
    const double sigma = blur_px * distance / kFocalPx / texel;
    cv::GaussianBlur(image, image, cv::Size(0, 0), std::max(0.8, sigma));
  }

  // The ECD's shapes: one of each kind (draw_ecd_shape), dark on white paper, shuffled over a
  // jittered grid of kShapeColumns x kShapeRows cells, the sheet centred on the base camera's
  // target; behind it a plain white wall of the paper's grey, far larger than any view.
  void shapes_scene(double d, double texel) {
    const double paper = kShapePaper;
    const double spacing = kShapeSpacingM * d / 1.5;
    const int cell = static_cast<int>(spacing / texel);
    const int w = cell * kShapeColumns, h = cell * kShapeRows;
    cv::Mat1b image(h, w, static_cast<unsigned char>(paper * 255));
    static_assert(kShapeColumns * kShapeRows == kEcdShapeKinds, "one cell for each kind");
    std::vector<int> kinds(kEcdShapeKinds);
    for (int i = 0; i < kEcdShapeKinds; ++i) kinds[static_cast<std::size_t>(i)] = i;
    for (int i = kEcdShapeKinds - 1; i > 0; --i) {  // Fisher-Yates with uniform(): std::shuffle's order is the library's
      const int j = std::min(i, static_cast<int>(uniform(rng, 0, i + 1)));
      std::swap(kinds[static_cast<std::size_t>(i)], kinds[static_cast<std::size_t>(j)]);
    }
    for (int row = 0; row < kShapeRows; ++row) {
      for (int column = 0; column < kShapeColumns; ++column) {
        const cv::Point2d centre(cell * (column + uniform(rng, 0.35, 0.65)), cell * (row + uniform(rng, 0.35, 0.65)));
        const double radius = cell * uniform(rng, 0.2, 0.3), angle = uniform(rng, 0, 2 * kPi);
        draw_ecd_shape(image, kinds[static_cast<std::size_t>(row * kShapeColumns + column)], centre, radius, angle,
                       uniform(rng, kShapeGreyLow, kShapeGreyHigh), paper);
      }
    }
    lens_blur(image, d, texel);
    const double sheet_w = w * texel, sheet_h = h * texel;
    wall(d, sheet_w, -sheet_h / 2, sheet_h / 2, to_log(image, settings.texture_contrast), texel);
    // The wall: 2 mm behind the sheet, uniform (one coarse texel grid suffices).
    const double wall_texel = 0.05, wall_w = 8.0 * d, wall_h = 6.0 * d;
    int ww = 0, wh = 0;
    canvas_size(wall_w, wall_h, wall_texel, ww, wh);
    cv::Mat1b plain(wh, ww, static_cast<unsigned char>(paper * 255));
    wall(d + 0.002, wall_w, -wall_h / 2, wall_h / 2, to_log(plain, settings.texture_contrast), wall_texel);
  }

  // Photographs side by side (a poster of prints), over a faint paper texture.
  cv::Mat1f poster_texture(int w, int h, double cell_m, double texel) {
    cv::Mat1b image = noise_to_bytes(fractal_noise(w, h, rng, 12, 5, 0.6), 0.6, 0.8);
    const int cell = std::max(8, static_cast<int>(cell_m / texel));
    photo_collage(image, rng, cell, 0.08, 0.92, true);
    lens_blur(image, settings.distance_m, texel);
    return to_log(image, settings.texture_contrast);
  }

  // A floor littered with papers and prints over a carpet.
  cv::Mat1f floor_texture(int w, int h, double texel) {
    cv::Mat1b image = noise_to_bytes(fractal_noise(w, h, rng, 200, 4, 0.65), 0.2, 0.7);
    photo_collage(image, rng, static_cast<int>(0.6 / texel), 0.1, 0.9, false);
    lens_blur(image, settings.distance_m, texel);
    return to_log(image, settings.texture_contrast);
  }

  // Fractal noise with scattered shapes: carpet, wood, paper clutter.
  cv::Mat1f speckled_texture(int w, int h, double lo, double hi, double cells, double shapes, double min_px, double max_px) {
    cv::Mat1b image = noise_to_bytes(fractal_noise(w, h, rng, cells, 4, 0.65), lo, hi);
    draw_shapes(image, rng, static_cast<int>(shapes), min_px, max_px, 0.03, 0.97, cv::Rect(0, 0, w, h));
    cv::GaussianBlur(image, image, cv::Size(0, 0), 0.8);
    return to_log(image, settings.texture_contrast);
  }

  // An upright box on the plane z = base_z, rotated by yaw; top and four sides (and the bottom if
  // `bottom`: seen from below), each textured: printed, or `cloth` (plain clothes, kClothFoldGrey).
  // `body` >= 0: in that moving body's frame.
  void box(const Eigen::Vector3d& base_centre, double sx, double sy, double sz, double yaw, double texel, bool bottom = false,
           int body = -1, bool cloth = false) {
    const Eigen::Matrix3d R = so3_exp(Eigen::Vector3d::UnitZ() * yaw);
    const Eigen::Vector3d ex = R.col(0), ey = R.col(1), ez = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d c = base_centre - ex * (sx / 2) - ey * (sy / 2);  // bottom corner
    const double shade_top = 0.0, shade_side[4] = {-0.12, -0.22, -0.3, -0.18};
    struct Face {
      Eigen::Vector3d corner, u, v;
      double eu, ev, shade;
    };
    // Axes chosen so that u x v points out of the box.
    const Face faces[6] = {
        {c + ez * sz, ex, ey, sx, sy, shade_top},
        {c + ey * sy, ex, -ey, sx, sy, -0.35},                              // bottom
        {c + ex * sx + ez * sz, -ex, -ez, sx, sz, shade_side[0]},           // -y side
        {c + ey * sy + ez * sz, ex, -ez, sx, sz, shade_side[1]},            // +y side
        {c + ez * sz, ey, -ez, sy, sz, shade_side[2]},                      // -x side
        {c + ex * sx + ey * sy + ez * sz, -ey, -ez, sy, sz, shade_side[3]},  // +x side
    };
    const double base_grey = uniform(rng, 0.25, 0.8);
    for (int k = 0; k < 6; ++k) {
      const Face& f = faces[k];
      if (k == 1 && !bottom) continue;
      int w = 0, h = 0;
      canvas_size(f.eu, f.ev, texel, w, h);
      // Printed boxes: photographs wrapped around them.
      cv::Mat1b image(h, w, static_cast<unsigned char>(base_grey * 255));
      if (cloth) {
        image = noise_to_bytes(fractal_noise(w, h, rng, 4, 3, 0.5), base_grey - kClothFoldGrey, base_grey + kClothFoldGrey);
      } else {
        photo_collage(image, rng, static_cast<int>(kBoxPrintM / texel), std::max(0.03, base_grey - 0.4),
                      std::min(0.97, base_grey + 0.4), false);
      }
      lens_blur(image, settings.distance_m, texel);
      add(f.corner, f.u, f.v, f.eu, f.ev, to_log(image, settings.texture_contrast), texel, f.shade, false, body);
    }
  }

  // A person seated at the desk's left end, turned towards the monitor, who sways, leans and
  // turns as people at a desk do (the ECD's dynamic_*: someone moving at an office desk): legs,
  // a torso, the forearms on the desk and a head, in plain clothes, on a smooth path drawn
  // from the seed. Built last, so that the static scene's textures are the same with or without
  // the person.
  void person(const Eigen::Vector3d& seat) {
    const int body = static_cast<int>(built.scene.bodies.size());
    MovingBody sitter;
    sitter.rest = seat;
    sitter.rest_yaw = kPi / 2;  // facing +x, the monitor
    auto harmonic = [&](double a_lo, double a_hi, double f_lo, double f_hi) {
      return MovingBody::Harmonic{uniform(rng, a_lo, a_hi), uniform(rng, f_lo, f_hi), uniform(rng, 0, 2 * kPi)};
    };
    // Metres and radians: slow leaning to and from the desk and sideways, a quicker shuffle, the
    // breath, and turning between the monitor and the room.
    sitter.x = {harmonic(0.08, 0.15, 0.08, 0.2), harmonic(0.03, 0.06, 0.4, 0.8)};
    sitter.y = {harmonic(0.05, 0.1, 0.08, 0.2), harmonic(0.02, 0.04, 0.4, 0.8)};
    sitter.z = {harmonic(0.01, 0.02, 0.2, 0.4)};
    sitter.yaw = {harmonic(0.3, 0.5, 0.05, 0.15), harmonic(0.05, 0.1, 0.3, 0.6)};
    built.scene.bodies.push_back(sitter);
    const double texel = settings.texel_m;
    // In the body frame, facing -y: thighs forward from the seat, torso, forearms on the desk, head.
    box(Eigen::Vector3d(0, -0.12, 0), 0.36, 0.42, 0.5, 0, texel, false, body, true);
    box(Eigen::Vector3d(0, 0.05, 0.5), 0.42, 0.22, 0.6, 0, texel, false, body, true);
    box(Eigen::Vector3d(0, -0.26, 0.8), 0.46, 0.34, 0.08, 0, texel, false, body, true);
    box(Eigen::Vector3d(0, 0.05, 1.13), 0.17, 0.2, 0.23, 0, texel, true, body, true);
  }

  // Boxes on the plane z = base_z around (0, centre_y), not overlapping.
  void scatter_boxes(int count, double base_z, double centre_y, double spread_x, double spread_y, double min_size,
                     double max_size, double min_height, double max_height, double texel) {
    std::vector<Eigen::Vector3d> placed;  // x, y, radius
    for (int attempt = 0; attempt < 400 && static_cast<int>(placed.size()) < count; ++attempt) {
      const double sx = uniform(rng, min_size, max_size), sy = uniform(rng, min_size, max_size);
      const double sz = uniform(rng, min_height, max_height);
      const double x = uniform(rng, -spread_x, spread_x), y = centre_y + uniform(rng, -spread_y, spread_y);
      const double radius = 0.5 * std::hypot(sx, sy);
      bool free = true;
      for (const auto& other : placed) free = free && std::hypot(x - other.x(), y - other.y()) > radius + other.z() + 0.03;
      if (!free) continue;
      placed.emplace_back(x, y, radius);
      box(Eigen::Vector3d(x, y, base_z), sx, sy, sz, uniform(rng, -0.6, 0.6), texel);
    }
  }

  void build() {
    const double d = settings.distance_m, texel = settings.texel_m;
    const std::string& type = settings.type;
    built.scene.background_log = static_cast<float>(std::log(0.3));
    if (type == "shapes" || type == "poster" || type == "dot") {
      built.base_position = Eigen::Vector3d::Zero();
      built.base_target = Eigen::Vector3d(0, d, 0);
      light_centre = Eigen::Vector3d(-0.3 * d, d, 0.2 * d);
      light_sigma = 0.35 * d;
      if (type == "shapes") {
        shapes_scene(d, texel);
        return;
      }
      const double width = 3.0 * d, height = 2.4 * d;
      int w = 0, h = 0;
      canvas_size(width, height, texel, w, h);
      cv::Mat1f log_texture;
      if (type == "poster") {
        log_texture = poster_texture(w, h, 0.3, texel);
      } else {
        cv::Mat1b image(h, w, static_cast<unsigned char>(230));
        const Eigen::Vector3d offset = settings.dot_position - Eigen::Vector3d(-width / 2, d, height / 2);
        const cv::Point2d centre(offset.x() / texel, -offset.z() / texel);
        const int shift = 8;  // sub-texel centre
        cv::circle(image, cv::Point(static_cast<int>(std::lround((centre.x - 0.5) * (1 << shift))),
                                    static_cast<int>(std::lround((centre.y - 0.5) * (1 << shift)))),
                   static_cast<int>(std::lround(settings.dot_radius_m / texel * (1 << shift))), cv::Scalar(10), cv::FILLED,
                   cv::LINE_AA, shift);
        log_texture = to_log(image, 1.0);
      }
      wall(d, width, -height / 2, height / 2, log_texture, texel);
      return;
    }
    if (type == "boxes" || type == "desk") {
      const bool desk = type == "desk";
      const double eye = desk ? 1.3 : 1.35;  // the recordings' camera heights
      const double top_z = desk ? 0.75 : 0.0;  // the surface the objects stand on
      built.base_position = Eigen::Vector3d(0, 0, eye);
      built.base_target = Eigen::Vector3d(0, d, top_z + 0.15);
      light_centre = Eigen::Vector3d(0.35 * d, d, top_z + 0.2);
      light_sigma = 0.3 * d;
      const double texel_floor = 2 * texel;
      const double wall_y = d + (desk ? 0.7 : 0.9);
      int w = 0, h = 0;
      // The floor: from behind the camera to the wall.
      const double floor_w = 6.0 * d, floor_l = wall_y + 1.0;
      canvas_size(floor_w, floor_l, texel_floor, w, h);
      add(Eigen::Vector3d(-floor_w / 2, -1.0, 0.0), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), floor_w, floor_l,
          floor_texture(w, h, texel_floor),
          texel_floor, 0.0, true);
      // The wall behind, with posters on it.
      const double wall_w = 6.0 * d, wall_h = 2.6;
      canvas_size(wall_w, wall_h, texel_floor, w, h);
      // A cluttered room: the wall is covered with pictures, shelves and furniture fronts (the desk's
      // at kDeskWallContrast: a plain wall).
      cv::Mat1b wall_image = noise_to_bytes(fractal_noise(w, h, rng, 20, 5, 0.6), 0.4, 0.8);
      photo_collage(wall_image, rng, static_cast<int>(0.4 / texel_floor), 0.1, 0.9, false);
      lens_blur(wall_image, wall_y, texel_floor);
      const double wall_contrast = settings.texture_contrast * (desk ? kDeskWallContrast : kBoxesWallContrast);
      wall(wall_y, wall_w, 0.0, wall_h, to_log(wall_image, wall_contrast), texel_floor);
      if (desk) {
        // A desk top with office objects: monitor, books, boxes.
        const double desk_w = 1.8, desk_d = 0.9;
        canvas_size(desk_w, desk_d, texel, w, h);
        add(Eigen::Vector3d(-desk_w / 2, d - desk_d / 2, top_z), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), desk_w, desk_d,
            speckled_texture(w, h, 0.3, 0.8, 120, kDeskObjectsPerM2 * desk_w * desk_d, kDeskObjectMinM / texel,
                             kDeskObjectMaxM / texel), texel, 0.1, true);
        box(Eigen::Vector3d(0.0, d + 0.25, top_z), 0.6, 0.06, 0.4, 0.05, texel);  // monitor
        scatter_boxes(6, top_z, d - 0.1, 0.75, 0.25, 0.08, 0.3, 0.03, 0.25, texel);
        if (settings.person) person(Eigen::Vector3d(-0.5, d - 0.2, 0.0));
      } else {
        scatter_boxes(7, 0.0, d, 0.8, 0.5, 0.2, 0.5, 0.12, 0.5, texel);
      }
      return;
    }
    throw std::invalid_argument("unknown scene type '" + type + "'");
  }
};

double harmonic_sum(const std::vector<MovingBody::Harmonic>& terms, double t) {
  double sum = 0;
  for (const auto& h : terms) sum += h.amplitude * std::sin(2 * kPi * h.frequency_hz * t + h.phase);
  return sum;
}

}  // namespace

void draw_ecd_shape(cv::Mat1b& image, int kind, const cv::Point2d& centre, double radius, double angle, double grey,
                    double paper) {
  // Sub-texel vertices, no anti-aliasing: the lens blur (5-6 texels at the wall) smooths the edges,
  // and fillPoly's filling of the texels an edge touches (~0.5 texel, 1 mm) is far below it.
  constexpr int kShift = 4;
  const auto fill = [&](const std::vector<cv::Point2d>& corners, double level) {
    std::vector<cv::Point> polygon;
    for (const auto& c : corners) {
      const double x = c.x * std::cos(angle) - c.y * std::sin(angle), y = c.x * std::sin(angle) + c.y * std::cos(angle);
      polygon.emplace_back(static_cast<int>(std::lround((centre.x + x * radius) * (1 << kShift))),
                           static_cast<int>(std::lround((centre.y + y * radius) * (1 << kShift))));
    }
    cv::fillPoly(image, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(level * 255), cv::LINE_8, kShift);
  };
  // Corners on the unit circle (radius 1), alternating with inner ones at `inner` for stars.
  const auto regular = [](int n, double inner, double scale) {
    std::vector<cv::Point2d> corners;
    for (int c = 0; c < n * (inner > 0 ? 2 : 1); ++c) {
      const double a = 2 * kPi * c / (n * (inner > 0 ? 2 : 1)) - kPi / 2;
      const double r = (inner > 0 && c % 2 == 1 ? inner : 1.0) * scale;
      corners.emplace_back(r * std::cos(a), r * std::sin(a));
    }
    return corners;
  };
  switch (kind) {
    case 0:  // ellipse, axes 1 and 0.6
    case 11: {  // circle, radius 0.85
      const double a = kind == 0 ? 1.0 : 0.85, b = kind == 0 ? 0.6 : 0.85;
      std::vector<cv::Point2d> corners;
      for (int c = 0; c < 64; ++c) corners.emplace_back(a * std::cos(2 * kPi * c / 64), b * std::sin(2 * kPi * c / 64));
      fill(corners, grey);
      break;
    }
    case 1:  // a bar, 4 : 1.4 (the longest shape of the windows)
      fill({{-2, -0.7}, {2, -0.7}, {2, 0.7}, {-2, 0.7}}, grey);
      break;
    case 2: fill(regular(3, 0, 1), grey); break;
    case 3:  // a triangle's thick outline
      fill(regular(3, 0, 1), grey);
      fill(regular(3, 0, 0.5), paper);
      break;
    case 4: fill(regular(6, 0, 0.85), grey); break;
    case 5: fill(regular(5, 0, 0.85), grey); break;
    case 6: fill(regular(5, 0.45, 1), grey); break;
    case 7: fill(regular(6, 0.55, 1), grey); break;
    case 8:  // chevron
      fill({{-0.8, -0.8}, {0, 0}, {0.8, -0.8}, {0.8, 0}, {0, 0.8}, {-0.8, 0}}, grey);
      break;
    case 9:  // arrow
      fill({{-1, -0.2}, {0.2, -0.2}, {0.2, -0.6}, {1, 0}, {0.2, 0.6}, {0.2, 0.2}, {-1, 0.2}}, grey);
      break;
    case 10: {  // a disc with a wedge of 70 degrees cut out
      std::vector<cv::Point2d> corners{{0, 0}};
      for (int c = 0; c <= 48; ++c) {
        const double a = kPi * 35 / 180 + (2 * kPi - kPi * 70 / 180) * c / 48;
        corners.emplace_back(0.8 * std::cos(a), 0.8 * std::sin(a));
      }
      fill(corners, grey);
      break;
    }
    default: throw std::invalid_argument("draw_ecd_shape: kind " + std::to_string(kind) + " is not one of 0-11");
  }
}

void equalize_print_detail(cv::Mat1b& image, double target_sd, double sigma_texels) {
  cv::Mat1f value, soft;
  image.convertTo(value, CV_32F);
  cv::GaussianBlur(value, soft, cv::Size(0, 0), sigma_texels);
  cv::Scalar mean_detail, sd_detail;
  cv::meanStdDev(value - soft, mean_detail, sd_detail);
  const double gain = std::clamp(target_sd / std::max(1e-3, sd_detail[0]), 0.4, 2.5);
  const double mean = cv::mean(value)[0];
  value = (value - mean) * gain + mean;
  value.convertTo(image, CV_8U);  // rounded, saturated
}

void MovingBody::pose(double t_s, Eigen::Matrix3d& R, Eigen::Vector3d& p) const {
  R = so3_exp(Eigen::Vector3d::UnitZ() * (rest_yaw + harmonic_sum(yaw, t_s)));
  p = rest + Eigen::Vector3d(harmonic_sum(x, t_s), harmonic_sum(y, t_s), harmonic_sum(z, t_s));
}

BuiltScene build_scene(const SceneSettings& settings, std::uint64_t seed) {
  Builder builder{settings, Rng(seed), {}, {}, 0.5};
  builder.build();
  if (builder.built.scene.rects.size() > 64) throw std::invalid_argument("a scene holds at most 64 rectangles");
  return std::move(builder.built);
}

}  // namespace es::sim
