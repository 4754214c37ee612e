#pragma once

// The renderer's textures: a float albedo image with its mipmaps and the trilinear lookup
// (internal to sim/src/camera).

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace cbfnav::sim::internal {

// A float albedo image and its pyramid (cv::pyrDown: texel j of level k is centred on
// level-0 continuous coordinate 2^k j + 0.5).
struct MipTexture {
  std::vector<cv::Mat> levels;       // CV_32F
  std::vector<float> inverse_scale;  // 2^-level
  double texel_m = 0.0;              // level-0 texel size

  void Build(const cv::Mat& level0, int min_size) {
    levels = {level0};
    while (std::min(levels.back().cols, levels.back().rows) >= 2 * min_size) {
      cv::Mat next;
      cv::pyrDown(levels.back(), next);
      levels.push_back(next);
    }
    for (std::size_t l = 0; l < levels.size(); ++l) {
      inverse_scale.push_back(1.0f / static_cast<float>(1 << l));
    }
  }
};

// floor for the texture coordinates (std::floor is a library call on the hot path).
inline int FloorInt(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}

inline float Bilinear(const cv::Mat& m, float x, float y, bool wrap) {
  const int x0 = FloorInt(x);
  const int y0 = FloorInt(y);
  const float fx = x - x0, fy = y - y0;
  int xa = x0, xb = x0 + 1, ya = y0, yb = y0 + 1;
  if (wrap) {  // power-of-two sizes (the ground texture): wrap by masking
    xa &= m.cols - 1;
    xb &= m.cols - 1;
    ya &= m.rows - 1;
    yb &= m.rows - 1;
  } else {
    xa = std::clamp(xa, 0, m.cols - 1);
    xb = std::clamp(xb, 0, m.cols - 1);
    ya = std::clamp(ya, 0, m.rows - 1);
    yb = std::clamp(yb, 0, m.rows - 1);
  }
  const float* ra = m.ptr<float>(ya);
  const float* rb = m.ptr<float>(yb);
  const float top = ra[xa] + fx * (ra[xb] - ra[xa]);
  const float bottom = rb[xa] + fx * (rb[xb] - rb[xa]);
  return top + fy * (bottom - top);
}

// log2 to ~0.01 (enough to pick a mip level), from the float's bits: with x = M 2^E,
// M in [1, 2), it is E - 1 + M (2 - M / 3) - 2/3 (a quadratic in the mantissa).
inline float FastLog2(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const int exponent = static_cast<int>((bits >> 23) & 0xff) - 127;
  bits = (bits & 0x007fffffu) | 0x3f800000u;  // the mantissa M in [1, 2)
  float mantissa;
  std::memcpy(&mantissa, &bits, sizeof mantissa);
  return static_cast<float>(exponent) - 1.0f + mantissa * (2.0f - 0.33333333f * mantissa) -
         0.6666667f;
}

// Trilinear lookup at level-0 continuous texel coordinates (cx, cy) at mip `level` (log2 of the
// footprint in level-0 texels, before the bias). The level is chosen one finer than the
// footprint (texels of half a pixel): plain trilinear mipmapping blurs edges by about a pixel,
// more than a real lens and pixel do, which biases sub-pixel corners inward.
inline float Sample(const MipTexture& t, float cx, float cy, float log2_footprint, bool wrap) {
  constexpr float kLodBias = -1.0f;
  const float level =
      std::clamp(log2_footprint + kLodBias, 0.0f, static_cast<float>(t.levels.size() - 1));
  const int l0 = static_cast<int>(level);
  const int l1 = std::min(l0 + 1, static_cast<int>(t.levels.size()) - 1);
  auto at_level = [&](int l) {
    const float scale = t.inverse_scale[l];
    return Bilinear(t.levels[l], (cx - 0.5f) * scale, (cy - 0.5f) * scale, wrap);
  };
  const float a = at_level(l0);
  const float weight = level - static_cast<float>(l0);
  if (l1 == l0 || weight == 0.0f) return a;  // e.g. a footprint finer than level 0
  return a + weight * (at_level(l1) - a);
}

}  // namespace cbfnav::sim::internal
