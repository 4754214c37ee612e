#pragma once

// The renderer's textures: a float albedo image with its mipmaps and the trilinear lookup
// (internal to sim/src/camera).

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

namespace cbfnav::sim::internal {

// One mip level as the lookup reads it: row-major texels, `stride` floats a row. Texel (x, y)
// is stored at (x >> block_shift, y >> block_shift): a level of constant square blocks (the
// markers' cells at level 0) is stored one value a block, so it stays in the L1 cache.
struct MipLevel {
  const float* texels = nullptr;
  int stride = 0, cols = 0, rows = 0;  // cols, rows: in texels, not stored values
  int block_shift = 0;
  int stride_shift = -1;       // log2 of a power-of-two stride (-1: not one)
  float inverse_scale = 1.0f;  // 2^-level
};

// A float albedo image and its pyramid (cv::pyrDown: texel j of level k is centred on
// level-0 continuous coordinate 2^k j + 0.5).
struct MipTexture {
  std::vector<cv::Mat> levels;  // CV_32F, owning the texels of `views`
  std::vector<MipLevel> views;
  double texel_m = 0.0;  // level-0 texel size

  // level0_block: the side, a power of two, of the square blocks of equal texels level0 is
  // made of (1: none); std::invalid_argument if it is not.
  void Build(const cv::Mat& level0, int min_size, int level0_block = 1) {
    levels = {level0.clone()};
    while (std::min(levels.back().cols, levels.back().rows) >= 2 * min_size) {
      cv::Mat next;
      cv::pyrDown(levels.back(), next);
      levels.push_back(next);
    }
    const int block_shift = std::countr_zero(static_cast<unsigned>(level0_block));
    if (level0_block != 1 << block_shift || level0.cols % level0_block != 0 ||
        level0.rows % level0_block != 0) {
      throw std::invalid_argument("MipTexture: level0_block must be a power of two dividing the size");
    }
    if (block_shift > 0) levels[0] = OneValueABlock(level0, level0_block);
    views.clear();
    for (std::size_t l = 0; l < levels.size(); ++l) {
      const cv::Mat& m = levels[l];
      const int shift = l == 0 ? block_shift : 0;
      const auto stride = static_cast<unsigned>(m.step1());
      views.push_back({m.ptr<float>(0), static_cast<int>(stride), m.cols << shift,
                       m.rows << shift, shift,
                       std::has_single_bit(stride) ? std::countr_zero(stride) : -1,
                       1.0f / static_cast<float>(1 << l)});
    }
  }

 private:
  static cv::Mat OneValueABlock(const cv::Mat& level0, int block) {
    cv::Mat blocks(level0.rows / block, level0.cols / block, CV_32F);
    for (int y = 0; y < level0.rows; ++y) {
      for (int x = 0; x < level0.cols; ++x) {
        const float texel = level0.at<float>(y, x);
        float& stored = blocks.at<float>(y / block, x / block);
        if (x % block == 0 && y % block == 0) {
          stored = texel;
        } else if (texel != stored) {
          throw std::invalid_argument("MipTexture: level 0 is not made of level0_block blocks");
        }
      }
    }
    return blocks;
  }
};

// floor for the texture coordinates (std::floor is a library call on the hot path).
inline int FloorInt(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}

// Where a bilinear lookup reads a level: the offsets of the two stored rows and columns of its
// 2x2 texels and the weights between them. Outside the level the texels wrap (sizes and
// stride powers of two: the ground) or are clamped to the edge (the markers).
struct BilinearTap {
  int top, bottom, left, right;
  float fx, fy;
};

template <bool kWrap>
inline BilinearTap TapAt(const MipLevel& m, float x, float y) {
  const int x0 = FloorInt(x);
  const int y0 = FloorInt(y);
  int xa = x0, xb = x0 + 1, ya = y0, yb = y0 + 1;
  if constexpr (kWrap) {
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
  const int s = m.block_shift;
  if constexpr (kWrap) {  // a shift, not a multiplication, which SSE2 lacks for 32-bit lanes
    return {(ya >> s) << m.stride_shift, (yb >> s) << m.stride_shift, xa >> s, xb >> s, x - x0,
            y - y0};
  }
  return {(ya >> s) * m.stride, (yb >> s) * m.stride, xa >> s, xb >> s, x - x0, y - y0};
}

inline float Read(const float* texels, const BilinearTap& t) {
  const float* ra = texels + t.top;
  const float* rb = texels + t.bottom;
  const float top = ra[t.left] + t.fx * (ra[t.right] - ra[t.left]);
  const float bottom = rb[t.left] + t.fx * (rb[t.right] - rb[t.left]);
  return top + t.fy * (bottom - top);
}

inline float Bilinear(const MipLevel& m, float x, float y, bool wrap) {
  return Read(m.texels, wrap ? TapAt<true>(m, x, y) : TapAt<false>(m, x, y));
}

// The taps of lookups [begin, end) at one level (of one texture, or of textures of one shape)
// at level-0 continuous coordinates (scale x[i], scale y[i]), in a loop the compiler
// vectorizes; then each lookup's read, from its own texture's texels. The arithmetic is
// Sample's.
struct BilinearTaps {
  static constexpr int kMax = 256;
  int top[kMax], bottom[kMax], left[kMax], right[kMax];
  float fx[kMax], fy[kMax];

  template <bool kWrap>
  void Compute(const MipLevel& m, const float* x, const float* y, float scale, int begin,
               int end) {
    const MipLevel level = m;  // a copy: the stores below could alias m for the compiler
    for (int i = begin; i < end; ++i) {
      const BilinearTap t = TapAt<kWrap>(level, (x[i] * scale - 0.5f) * level.inverse_scale,
                                         (y[i] * scale - 0.5f) * level.inverse_scale);
      top[i] = t.top;
      bottom[i] = t.bottom;
      left[i] = t.left;
      right[i] = t.right;
      fx[i] = t.fx;
      fy[i] = t.fy;
    }
  }
  float Read(const float* texels, int i) const {
    return internal::Read(texels, {top[i], bottom[i], left[i], right[i], fx[i], fy[i]});
  }
};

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

// The mip level is chosen one finer than the footprint (texels of half a pixel): plain trilinear
// mipmapping blurs edges by about a pixel, more than a real lens and pixel do, which biases
// sub-pixel corners inward.
constexpr float kLodBias = -1.0f;

// Trilinear lookup at level-0 continuous texel coordinates (cx, cy) at mip `level` (log2 of the
// footprint in level-0 texels, before the bias kLodBias). A footprint at or below
// 2^-kLodBias texels reads level 0 alone.
inline float Sample(const MipTexture& t, float cx, float cy, float log2_footprint, bool wrap) {
  const int last = static_cast<int>(t.views.size()) - 1;
  const float level = std::clamp(log2_footprint + kLodBias, 0.0f, static_cast<float>(last));
  const int l0 = static_cast<int>(level);
  const int l1 = std::min(l0 + 1, last);
  auto at_level = [&](int l) {
    const MipLevel& m = t.views[l];
    return Bilinear(m, (cx - 0.5f) * m.inverse_scale, (cy - 0.5f) * m.inverse_scale, wrap);
  };
  const float a = at_level(l0);
  const float weight = level - static_cast<float>(l0);
  if (l1 == l0 || weight == 0.0f) return a;  // e.g. a footprint finer than level 0
  return a + weight * (at_level(l1) - a);
}

// Sample (clamped at the edges) for n <= BilinearTaps::kMax lookups into textures of one shape
// (a layout's markers), into out. When all read the same two levels (the usual case: one
// marker size at one distance) the taps are computed for all at once, vectorized; the values
// are Sample's either way.
inline void SampleClampedMany(const MipTexture* const* textures, const float* cx, const float* cy,
                              const float* log2_footprint, int n, float* out) {
  if (n == 0) return;
  const MipTexture& shape = *textures[0];
  const int last = static_cast<int>(shape.views.size()) - 1;
  float level[BilinearTaps::kMax];
  int lowest = last, highest = 0, blended = 0;
  for (int k = 0; k < n; ++k) {
    level[k] = std::clamp(log2_footprint[k] + kLodBias, 0.0f, static_cast<float>(last));
    const int l0 = static_cast<int>(level[k]);
    lowest = std::min(lowest, l0);
    highest = std::max(highest, l0);
    blended += level[k] != static_cast<float>(l0);
  }
  if (lowest != highest) {
    for (int k = 0; k < n; ++k) out[k] = Sample(*textures[k], cx[k], cy[k], log2_footprint[k], false);
    return;
  }
  const int l0 = lowest, l1 = std::min(l0 + 1, last);
  BilinearTaps taps0, taps1;
  taps0.Compute<false>(shape.views[l0], cx, cy, 1.0f, 0, n);
  // The coarser level only where some lookup blends it in (not below the finest level's
  // footprint, close to the markers).
  if (l1 != l0 && blended > 0) taps1.Compute<false>(shape.views[l1], cx, cy, 1.0f, 0, n);
  for (int k = 0; k < n; ++k) {
    const float a = taps0.Read(textures[k]->views[l0].texels, k);
    const float weight = level[k] - static_cast<float>(l0);
    out[k] = l1 == l0 || weight == 0.0f
                 ? a
                 : a + weight * (taps1.Read(textures[k]->views[l1].texels, k) - a);
  }
}

}  // namespace cbfnav::sim::internal
