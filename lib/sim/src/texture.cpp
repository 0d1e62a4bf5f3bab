#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "es/sim/scene.hpp"

namespace es::sim {

Texture make_texture(cv::Mat1f level0, double texel_m) {
  Texture texture;
  texture.texel_m = texel_m;
  texture.levels.push_back(level0);
  while (texture.levels.back().cols >= 8 && texture.levels.back().rows >= 8) {
    cv::Mat1f next;
    cv::pyrDown(texture.levels.back(), next);
    texture.levels.push_back(next);
  }
  for (std::size_t k = 0; k < texture.levels.size(); ++k) {
    texture.inverse_texel.push_back(static_cast<float>(1.0 / (texel_m * std::ldexp(1.0, static_cast<int>(k)))));
  }
  return texture;
}

}  // namespace es::sim
