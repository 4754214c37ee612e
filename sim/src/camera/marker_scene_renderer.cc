#include "cbfnav/sim/camera/marker_scene_renderer.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "mip_texture.h"

namespace cbfnav::sim {
namespace {

using estimation::CameraIntrinsics;
using estimation::MarkerLayout;
using internal::FastLog2;
using internal::MipTexture;
using internal::Sample;

constexpr int kTexelsPerCell = 16;  // marker cells are drawn exactly, 16 texels each
constexpr int kMarginCells = 2;     // white texels around each marker texture, for the mipmaps

struct PadMarker {
  Eigen::Vector2f centre_L;
  Eigen::Matrix2f R_L_A;  // in-plane rotation of the marker frame
  float half_texture_m = 0.0f;
  float corner_offset_texels = 0.0f;  // continuous coordinate of the marker edge
  float inverse_texel = 0.0f;         // 1 / texel size, 1/m
  MipTexture texture;                 // of one shape for all of a layout's markers
};

struct Pad {
  Eigen::Isometry3d T_W_L;
  float pad_min[2], pad_max[2];      // white quiet zone, in L
  float plate_min[2], plate_max[2];  // dark robot top, in L
  float inverse_f_texel = 0.0f;      // 1 / (focal length x the markers' texel size)
  std::vector<PadMarker> markers;
  // A grid over the white pad: per cell, the markers (in list order) whose texture square may
  // cover a point of it, so a pixel tests one marker or two instead of all; and whether the
  // first of them covers all of it (then it is every point's first covering marker, untested).
  float cell_m = 1.0f;
  int grid_x = 0, grid_y = 0;
  std::vector<int> cell_start;  // grid_x * grid_y + 1 offsets into cell_markers
  std::vector<int> cell_markers;
  std::vector<std::uint8_t> cell_covered;

  void BuildGrid() {
    // Beyond the cells and within the squares, m: far more than the rounding of a pixel's hit,
    // of its cell and of its test against a square, all in float.
    constexpr float kMargin = 1e-4f;
    float half = 0.0f;
    for (const PadMarker& m : markers) half = std::max(half, m.half_texture_m);
    // A quarter of a texture's half side: most cells lie in one marker's square.
    cell_m = std::max(0.25f * half, 1e-3f);
    grid_x = std::max(1, static_cast<int>(std::ceil((pad_max[0] - pad_min[0]) / cell_m)));
    grid_y = std::max(1, static_cast<int>(std::ceil((pad_max[1] - pad_min[1]) / cell_m)));
    cell_start.assign(1, 0);
    cell_markers.clear();
    cell_covered.clear();
    for (int gy = 0; gy < grid_y; ++gy) {
      for (int gx = 0; gx < grid_x; ++gx) {
        const Eigen::Vector2f lo(pad_min[0] + gx * cell_m - kMargin,
                                 pad_min[1] + gy * cell_m - kMargin);
        const Eigen::Vector2f hi = lo + Eigen::Vector2f::Constant(cell_m + 2.0f * kMargin);
        for (int k = 0; k < static_cast<int>(markers.size()); ++k) {
          // The square's bounding box in L (its half extents |R| h) against the cell's.
          const PadMarker& m = markers[k];
          const Eigen::Vector2f extent = m.R_L_A.cwiseAbs().rowwise().sum() * m.half_texture_m;
          if (((m.centre_L - extent).array() <= hi.array()).all() &&
              ((m.centre_L + extent).array() >= lo.array()).all()) {
            cell_markers.push_back(k);
          }
        }
        const bool any = static_cast<int>(cell_markers.size()) > cell_start.back();
        cell_covered.push_back(any &&
                               Covers(markers[cell_markers[cell_start.back()]], lo, hi, kMargin));
        cell_start.push_back(static_cast<int>(cell_markers.size()));
      }
    }
  }

  // Whether the marker's square, less the margin, holds the box lo..hi (its four corners).
  static bool Covers(const PadMarker& m, const Eigen::Vector2f& lo, const Eigen::Vector2f& hi,
                     float margin) {
    for (const Eigen::Vector2f& corner :
         {lo, Eigen::Vector2f(hi.x(), lo.y()), hi, Eigen::Vector2f(lo.x(), hi.y())}) {
      const Eigen::Vector2f a = m.R_L_A.transpose() * (corner - m.centre_L);
      if (a.cwiseAbs().maxCoeff() > m.half_texture_m - margin) return false;
    }
    return true;
  }
};

// A plane in the camera frame for one frame: points o + s1 e1 + s2 e2, normal n.
struct PlaneInCamera {
  Eigen::Vector3f n, e1, e2;
  float n_o = 0.0f, e1_o = 0.0f, e2_o = 0.0f;
};

PlaneInCamera ToCamera(const Eigen::Isometry3d& T_Copt_P) {
  PlaneInCamera p;
  const Eigen::Vector3d o = T_Copt_P.translation();
  p.e1 = T_Copt_P.linear().col(0).cast<float>();
  p.e2 = T_Copt_P.linear().col(1).cast<float>();
  p.n = T_Copt_P.linear().col(2).cast<float>();
  p.n_o = static_cast<float>(T_Copt_P.linear().col(2).dot(o));
  p.e1_o = static_cast<float>(T_Copt_P.linear().col(0).dot(o));
  p.e2_o = static_cast<float>(T_Copt_P.linear().col(1).dot(o));
  return p;
}

// Where a pad's plate can appear in a frame: its outline on the ray plane z = 1 of Copt (the
// rays [x, y, 1] that meet the plate lie inside it), or everywhere when a corner of the plate
// is near or behind the camera's plane (the outline is then unbounded).
struct PlateOutline {
  bool everywhere = true;
  std::array<Eigen::Vector2d, 4> corners;  // a convex quadrilateral, in order
};

PlateOutline OutlineOnRayPlane(const Eigen::Isometry3d& T_Copt_L, const Pad& pad) {
  constexpr double kMinDepth = 0.01;  // m
  PlateOutline outline;
  const double x[4] = {pad.plate_min[0], pad.plate_max[0], pad.plate_max[0], pad.plate_min[0]};
  const double y[4] = {pad.plate_min[1], pad.plate_min[1], pad.plate_max[1], pad.plate_max[1]};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d p = T_Copt_L * Eigen::Vector3d(x[k], y[k], 0.0);
    if (p.z() < kMinDepth) return outline;
    outline.corners[k] = p.head<2>() / p.z();
  }
  outline.everywhere = false;
  return outline;
}

// The x extent [lo, hi] of a convex outline within the band y0 <= y <= y1 (lo > hi: the band
// misses it). The extremes lie at the ends of the edges' parts inside the band.
std::pair<double, double> XExtentInBand(const std::array<Eigen::Vector2d, 4>& corners, double y0,
                                        double y1) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d& p = corners[k];
    const Eigen::Vector2d& q = corners[(k + 1) % 4];
    double t0 = 0.0, t1 = 1.0;  // the edge p + t (q - p) within the band
    const double dy = q.y() - p.y();
    if (dy == 0.0) {
      if (p.y() < y0 || p.y() > y1) continue;
    } else {
      const double ta = (y0 - p.y()) / dy, tb = (y1 - p.y()) / dy;
      t0 = std::max(t0, std::min(ta, tb));
      t1 = std::min(t1, std::max(ta, tb));
      if (t0 > t1) continue;
    }
    for (const double t : {t0, t1}) {
      const double xt = p.x() + t * (q.x() - p.x());
      lo = std::min(lo, xt);
      hi = std::max(hi, xt);
    }
  }
  return {lo, hi};
}

constexpr float kSkyAlbedo = 0.4f;  // nothing hit (horizon): overcast sky seen through haze
constexpr int kSpanPixels = 256;    // pixels of a row shaded together
static_assert(kSpanPixels <= internal::BilinearTaps::kMax);
// Beyond a plate's outline, on the ray plane (~0.3 px at f = 320): far more than the float
// intersection's rounding, so a pixel left out would have missed the plate anyway.
constexpr double kOutlineMargin = 1e-3;

// What shading needs of a frame besides the scene.
struct FrameShading {
  PlaneInCamera ground;
  float white = 0.0f, plate = 0.0f, gain = 0.0f;
  float ground_inverse_texel = 0.0f, ground_inverse_f_texel = 0.0f;
};

// Pixels [u_begin, u_end) of row v.
struct RowSegment {
  int v, u_begin, u_end;
};

// A run of pixels of one row: their rays and, per pixel, the nearest plate hit so far and the
// albedo seen.
struct PixelSpan {
  const float* ray_x;
  const float* ray_y;
  const float* ray_norm15;
  int size;
  float depth[kSpanPixels];
  float albedo[kSpanPixels];
};

// log2 of the pixel's footprint on a plane hit at distance lambda along the ray, in texels:
// lambda |r| / (f sqrt(|n.r| / |r|)) / texel.
inline float Log2Footprint(float lambda, float ray_norm15, float n_r, float inverse_f_texel) {
  const float x = lambda * ray_norm15 * inverse_f_texel / std::sqrt(std::abs(n_r));
  return FastLog2(std::max(x, 1e-6f));
}

// The x extent [lo, hi] on the ray plane where a row's rays (their y within [y_min, y_max]) may
// meet the plate, margin included (lo > hi: nowhere).
std::pair<float, float> PlateXOnRow(const PlateOutline& outline, float y_min, float y_max) {
  constexpr float kInfinity = std::numeric_limits<float>::infinity();
  if (outline.everywhere) return {-kInfinity, kInfinity};
  const auto [lo, hi] =
      XExtentInBand(outline.corners, y_min - kOutlineMargin, y_max + kOutlineMargin);
  if (lo > hi) return {kInfinity, -kInfinity};
  return {static_cast<float>(lo - kOutlineMargin), static_cast<float>(hi + kOutlineMargin)};
}

// The span's pixels [begin, end) whose rays' x lies in the plate's extent on their row (all,
// when the rays' x is not ordered along the row).
std::pair<int, int> PlateColumns(std::pair<float, float> plate_x, const PixelSpan& span,
                                 bool ray_x_increasing) {
  const auto [lo, hi] = plate_x;
  if (lo > hi) return {0, 0};
  if (!ray_x_increasing) return {0, span.size};
  const float* x = span.ray_x;
  const int begin = static_cast<int>(std::lower_bound(x, x + span.size, lo) - x);
  const int end = static_cast<int>(std::upper_bound(x, x + span.size, hi) - x);
  return {begin, std::max(begin, end)};
}

// A plane's intersections with the rays r = [x, y, 1] of a span's pixels [begin, end).
struct PlaneHits {
  float n_r[kSpanPixels];                  // n . r: the ray meets the plane where |n_r| > 1e-6
  float lambda[kSpanPixels];               // where along r; in front of the camera where > 0
  float s1[kSpanPixels], s2[kSpanPixels];  // the hit in the plane's coordinates, m
};

// Every pixel's hit, in a loop the compiler vectorizes (the division is most of a pixel's
// arithmetic); the dot products summed in Eigen's order (x + (y + z)), so the values are those
// of the per-pixel Eigen expressions.
void IntersectPlane(const PlaneInCamera& plane, const PixelSpan& span, int begin, int end,
                    PlaneHits& hits) {
  const float nx = plane.n.x(), ny = plane.n.y(), nz = plane.n.z(), n_o = plane.n_o;
  const float e1x = plane.e1.x(), e1y = plane.e1.y(), e1z = plane.e1.z(), e1_o = plane.e1_o;
  const float e2x = plane.e2.x(), e2y = plane.e2.y(), e2z = plane.e2.z(), e2_o = plane.e2_o;
  const float* ray_x = span.ray_x;
  const float* ray_y = span.ray_y;
  for (int i = begin; i < end; ++i) {
    const float x = ray_x[i], y = ray_y[i];
    const float n_r = nx * x + (ny * y + nz);
    const float lambda = n_o / n_r;
    hits.n_r[i] = n_r;
    hits.lambda[i] = lambda;
    hits.s1[i] = lambda * (e1x * x + (e1y * y + e1z)) - e1_o;
    hits.s2[i] = lambda * (e2x * x + (e2y * y + e2z)) - e2_o;
  }
}

// Per pixel of a span, the tests of a pad's plate: whether it hit the white pad nearer than what
// it saw so far, and the pad's grid cell there.
struct PadTests {
  int in_pad[kSpanPixels], cell[kSpanPixels];
};

// The plate's and the pad's albedos and depths on the span's pixels [begin, end) where nearer
// than what they saw, and the PadTests. One loop for all pixels, which the compiler vectorizes
// (& rather than &&, no branches); the tests are those of one pixel at a time.
void ShadePlate(const Pad& pad, const FrameShading& frame, const PlaneHits& hits, int begin,
                int end, PixelSpan& span, PadTests& tests) {
  const float plate_x0 = pad.plate_min[0], plate_x1 = pad.plate_max[0];
  const float plate_y0 = pad.plate_min[1], plate_y1 = pad.plate_max[1];
  const float pad_x0 = pad.pad_min[0], pad_x1 = pad.pad_max[0];
  const float pad_y0 = pad.pad_min[1], pad_y1 = pad.pad_max[1];
  const float cell_m = pad.cell_m, white = frame.white, plate_albedo = frame.plate;
  const int grid_x = pad.grid_x, grid_y = pad.grid_y;
  for (int i = begin; i < end; ++i) {
    const float lambda = hits.lambda[i], s1 = hits.s1[i], s2 = hits.s2[i];
    const int nearer =
        (std::abs(hits.n_r[i]) >= 1e-6f) & (lambda > 0.0f) & !(lambda >= span.depth[i]);
    const int on_plate = !(s1 < plate_x0) & !(s1 > plate_x1) & !(s2 < plate_y0) & !(s2 > plate_y1);
    const int on_pad = !(s1 < pad_x0) & !(s1 > pad_x1) & !(s2 < pad_y0) & !(s2 > pad_y1);
    const int hit = nearer & on_plate;
    const float albedo = on_pad != 0 ? white : plate_albedo;
    span.depth[i] = hit != 0 ? lambda : span.depth[i];
    span.albedo[i] = hit != 0 ? albedo : span.albedo[i];
    tests.in_pad[i] = hit & on_pad;
    const int gx = std::min(static_cast<int>((s1 - pad_x0) / cell_m), grid_x - 1);
    const int gy = std::min(static_cast<int>((s2 - pad_y0) / cell_m), grid_y - 1);
    tests.cell[i] = gy * grid_x + gx;
  }
}

// The lookups into a pad's marker textures: which texture, where, for which pixel, and what
// the pixel's footprint needs.
struct MarkerLookups {
  const MipTexture* texture[kSpanPixels];
  float cx[kSpanPixels], cy[kSpanPixels];
  float lambda[kSpanPixels], ray_norm15[kSpanPixels], n_r[kSpanPixels];
  int pixel[kSpanPixels];
  int size = 0;
};

// The pixels of [begin, end) on the white pad that lie on a marker's texture square (the first
// in list order), and where.
void FindMarkers(const Pad& pad, const PlaneHits& hits, const PadTests& tests,
                 const PixelSpan& span, int begin, int end, MarkerLookups& lookups) {
  for (int i = begin; i < end; ++i) {
    if (tests.in_pad[i] == 0) continue;
    const float s1 = hits.s1[i], s2 = hits.s2[i];
    const int cell = tests.cell[i];
    const bool covered = pad.cell_covered[cell] != 0;
    for (int c = pad.cell_start[cell]; c < pad.cell_start[cell + 1]; ++c) {
      const PadMarker& m = pad.markers[pad.cell_markers[c]];
      const Eigen::Vector2f a = m.R_L_A.transpose() * (Eigen::Vector2f(s1, s2) - m.centre_L);
      if (!covered && (std::abs(a.x()) > m.half_texture_m || std::abs(a.y()) > m.half_texture_m)) {
        continue;
      }
      // Marker frame A: x right, y toward the printed bottom = texture column, row.
      const int k = lookups.size++;
      lookups.texture[k] = &m.texture;
      lookups.cx[k] = (a.x() + m.half_texture_m) * m.inverse_texel;
      lookups.cy[k] = (a.y() + m.half_texture_m) * m.inverse_texel;
      lookups.lambda[k] = hits.lambda[i];
      lookups.ray_norm15[k] = span.ray_norm15[i];
      lookups.n_r[k] = hits.n_r[i];
      lookups.pixel[k] = i;
      break;
    }
  }
}

// The markers' textures where the lookups fall, all at once: footprints vectorized, then
// SampleClampedMany.
void ShadeMarkers(const Pad& pad, const MarkerLookups& lookups, PixelSpan& span) {
  float lod[kSpanPixels], albedo[kSpanPixels];
  for (int k = 0; k < lookups.size; ++k) {
    lod[k] = Log2Footprint(lookups.lambda[k], lookups.ray_norm15[k], lookups.n_r[k],
                           pad.inverse_f_texel);
  }
  internal::SampleClampedMany(lookups.texture, lookups.cx, lookups.cy, lod, lookups.size, albedo);
  for (int k = 0; k < lookups.size; ++k) span.albedo[lookups.pixel[k]] = albedo[k];
}

// The pad's plate, quiet zone and markers on the span's pixels [begin, end), where nearer than
// what they already see.
void ShadePad(const Pad& pad, const PlaneInCamera& plane, const FrameShading& frame, int begin,
              int end, PixelSpan& span) {
  PlaneHits hits;
  IntersectPlane(plane, span, begin, end, hits);
  PadTests tests;
  ShadePlate(pad, frame, hits, begin, end, span, tests);
  MarkerLookups lookups;
  FindMarkers(pad, hits, tests, span, begin, end, lookups);
  ShadeMarkers(pad, lookups, span);
}

// Log2Footprint's x <= 1.9 (x^2 <= 3.6, rounding aside): FastLog2(x) <= 0.93, below the 1
// that the LOD bias takes past level 0. Such footprints on the ground need no logarithm.
constexpr float kSurelyLevel0 = 3.6f;
constexpr float kNoHit = std::numeric_limits<float>::max();  // a PixelSpan's depth: no plate

// The ground's pixels whose footprint may read past level 0: Sample's test, and Sample where
// it does (level0: the level-0 reads of ShadeGround).
void ShadeCoarserGround(const MipTexture& texture, const FrameShading& frame, const PlaneHits& hits,
                        const float* level0, int begin, int end, PixelSpan& span) {
  const float inverse_f_texel = frame.ground_inverse_f_texel;
  for (int i = begin; i < end; ++i) {
    const float n_r = hits.n_r[i], lambda = hits.lambda[i];
    const float w = lambda * span.ray_norm15[i] * inverse_f_texel;
    if (span.depth[i] != kNoHit || !(std::abs(n_r) > 1e-6f) || !(lambda > 0.0f) ||
        w * w <= kSurelyLevel0 * std::abs(n_r)) {
      continue;
    }
    const float lod = Log2Footprint(lambda, span.ray_norm15[i], n_r, inverse_f_texel);
    span.albedo[i] = lod + internal::kLodBias > 0.0f
                         ? Sample(texture, hits.s1[i] * frame.ground_inverse_texel,
                                  hits.s2[i] * frame.ground_inverse_texel, lod, true)
                         : level0[i];
  }
}

// The ground on the span's pixels that met no plate (those from the first to the last of them).
// Level 0 alone is read where the footprint allows (the ground's texels are finer than half a
// pixel up to ~5 m): its taps, vectorized, then its reads for every pixel without a test
// (wrapped, the taps stay inside the texture even where the ray missed the ground), then the
// pixels that keep it; ShadeCoarserGround the rest.
void ShadeGround(const MipTexture& texture, const FrameShading& frame, PixelSpan& span) {
  int begin = 0, end = span.size;
  while (begin < end && span.depth[begin] != kNoHit) ++begin;
  while (end > begin && span.depth[end - 1] != kNoHit) --end;
  if (begin == end) return;
  PlaneHits hits;
  IntersectPlane(frame.ground, span, begin, end, hits);
  internal::BilinearTaps taps;
  taps.Compute<true>(texture.views[0], hits.s1, hits.s2, frame.ground_inverse_texel, begin, end);
  float level0[kSpanPixels];
  const float* texels = texture.views[0].texels;
  for (int i = begin; i < end; ++i) level0[i] = taps.Read(texels, i);
  const float inverse_f_texel = frame.ground_inverse_f_texel;
  int unsure = 0;
  for (int i = begin; i < end; ++i) {  // & rather than &&: no branches, so it vectorizes
    const float n_r = hits.n_r[i], lambda = hits.lambda[i];
    const int ground = (span.depth[i] == kNoHit) & (std::abs(n_r) > 1e-6f) & (lambda > 0.0f);
    const float w = lambda * span.ray_norm15[i] * inverse_f_texel;
    const int fine = w * w <= kSurelyLevel0 * std::abs(n_r);
    const float seen = span.albedo[i], ground_albedo = level0[i];  // both read: no branch
    span.albedo[i] = (ground & fine) != 0 ? ground_albedo : seen;
    unsure += ground & (1 - fine);
  }
  if (unsure > 0) ShadeCoarserGround(texture, frame, hits, level0, begin, end, span);
}

// cv::saturate_cast<uchar>(x) in a form the compiler vectorizes: clamping to [0, 255] before
// rounding gives the same byte (both bounds are integers), and adding and subtracting 1.5 2^23
// rounds to the nearest integer, ties to even, as cvRound does.
inline std::uint8_t ToByte(float x) {
  constexpr float kRound = 12582912.0f;
  const float clamped = std::min(std::max(x, 0.0f), 255.0f);
  return static_cast<std::uint8_t>(static_cast<int>((clamped + kRound) - kRound));
}

cv::Mat MakeGroundTexture(std::uint64_t seed) {
  // Concrete-like: noise at several scales, albedo 0.25 .. 0.55.
  cv::RNG rng(seed ^ 0x9e3779b97f4a7c15ULL);
  cv::Mat sum = cv::Mat::zeros(512, 512, CV_32F);
  float weight = 1.0f;
  for (int size : {8, 32, 128, 512}) {
    // Upsampled from a 3x3 tiling and cropped to the centre tile, so the texture is periodic
    // and the tiled ground shows no seams.
    cv::Mat noise(size, size, CV_32F), up;
    rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::resize(cv::repeat(noise, 3, 3), up, cv::Size(3 * sum.cols, 3 * sum.rows), 0, 0,
               cv::INTER_CUBIC);
    sum += weight * up(cv::Rect(sum.cols, sum.rows, sum.cols, sum.rows));
    weight *= 0.6f;
  }
  double lo, hi;
  cv::minMaxLoc(sum, &lo, &hi);
  cv::Mat albedo;
  sum.convertTo(albedo, CV_32F, 0.30 / (hi - lo), 0.25 - 0.30 * lo / (hi - lo));
  return albedo;
}

}  // namespace

struct MarkerSceneRenderer::Scene {
  std::vector<Pad> pads;
  MipTexture ground;
  // Per pixel, computed once: the normalized ray [x, y, 1] in Copt and |ray|^1.5 (the
  // footprint's dependence on the ray's obliquity).
  cv::Mat ray_x, ray_y, ray_norm15;  // CV_32F
  // Per row: the extent of its rays' y (a distorted lens bends rows), and whether the rays' x
  // grows along every row (so a plate's columns are found by bisection).
  std::vector<float> row_y_min, row_y_max;
  bool ray_x_increasing = false;
  // Standard normal read noise, drawn once; each frame's rows start at random offsets.
  std::vector<float> noise_table;
  cv::RNG rng;
  // Per frame, kept to reuse their memory.
  std::vector<PlaneInCamera> pad_planes;
  std::vector<std::pair<float, float>> plate_x;  // PlateXOnRow of pad p, row v at p * rows + v
  cv::Mat radiance, blurred;                     // CV_32F
  std::vector<cv::Rect> asked;                   // the regions rendered, clipped
  std::vector<RowSegment> segments;              // the pixels shaded
  // The last frame asked for, so that it can be rendered whole afterwards.
  Eigen::Isometry3d last_T_W_D = Eigen::Isometry3d::Identity();
  RenderEffects last_effects;
  std::vector<int> row_noise_offset;  // into noise_table, per row of the last frame

  // Row v's albedos times the gain on its pixels [u_begin, u_end). Per span of pixels: each pad
  // on the pixels its plate may cover (pads in list order, the nearest hit kept), then the
  // ground on the rest. A pixel's value does not depend on the span it is shaded in.
  void ShadeRow(int v, int u_begin, int u_end, const FrameShading& frame, float* out) const {
    for (int u0 = u_begin; u0 < u_end; u0 += kSpanPixels) {
      PixelSpan span;  // its arrays filled below, not zeroed first
      span.ray_x = ray_x.ptr<float>(v) + u0;
      span.ray_y = ray_y.ptr<float>(v) + u0;
      span.ray_norm15 = ray_norm15.ptr<float>(v) + u0;
      span.size = std::min(kSpanPixels, u_end - u0);
      std::fill_n(span.depth, span.size, kNoHit);
      std::fill_n(span.albedo, span.size, kSkyAlbedo);
      for (std::size_t p = 0; p < pads.size(); ++p) {
        const auto [begin, end] = PlateColumns(plate_x[p * ray_x.rows + v], span, ray_x_increasing);
        ShadePad(pads[p], pad_planes[p], frame, begin, end, span);
      }
      ShadeGround(ground, frame, span);
      for (int i = 0; i < span.size; ++i) out[u0 + i] = span.albedo[i] * frame.gain;
    }
  }

  // The motion blur's kernel: the streak of the surface point on the principal ray (a robot's
  // top or the ground) between exposure start and mid-exposure, doubled for the whole exposure
  // and centred on the mid pose. One streak for the whole image: exact for pure translation
  // over a flat scene. Empty when there is none to draw.
  cv::Mat MotionBlurKernel(const estimation::CameraModel& camera, const Eigen::Isometry3d& T_W_D,
                           const Eigen::Isometry3d& T_W_D_start,
                           const PlaneInCamera& ground) const {
    const CameraIntrinsics& k = camera.intrinsics();
    const Eigen::Isometry3d T_W_Copt = T_W_D * camera.mount().T_D_Copt();
    const Eigen::Isometry3d T_Copt0_W = (T_W_D_start * camera.mount().T_D_Copt()).inverse();
    float depth = std::abs(ground.n.z()) > 1e-6f ? ground.n_o / ground.n.z() : -1.0f;
    for (std::size_t p = 0; p < pads.size(); ++p) {
      const PlaneInCamera& plane = pad_planes[p];
      if (std::abs(plane.n.z()) < 1e-6f) continue;
      const float lambda = plane.n_o / plane.n.z();
      const float s1 = lambda * plane.e1.z() - plane.e1_o, s2 = lambda * plane.e2.z() - plane.e2_o;
      const Pad& pad = pads[p];
      if (lambda > 0.0f && (depth <= 0.0f || lambda < depth) && s1 >= pad.plate_min[0] &&
          s1 <= pad.plate_max[0] && s2 >= pad.plate_min[1] && s2 <= pad.plate_max[1]) {
        depth = lambda;
      }
    }
    if (depth <= 0.0f) return {};
    const Eigen::Vector3d hit_W = T_W_Copt * Eigen::Vector3d(0, 0, depth);
    const Eigen::Vector3d p0 = T_Copt0_W * hit_W;
    if (p0.z() <= 0.01) return {};
    const Eigen::Vector2d streak =
        2.0 * (Eigen::Vector2d(k.fx_px * p0.x() / p0.z(), k.fy_px * p0.y() / p0.z()));
    const int half = static_cast<int>(std::ceil(0.5 * streak.norm()));
    if (half < 1) return {};
    cv::Mat kernel = cv::Mat::zeros(2 * half + 1, 2 * half + 1, CV_32F);
    const cv::Point2d c(half, half), d(0.5 * streak.x(), 0.5 * streak.y());
    cv::line(kernel, c - d, c + d, cv::Scalar(1.0), 1, cv::LINE_AA);
    kernel /= cv::sum(kernel)[0];
    return kernel;
  }
};

MarkerSceneRenderer::~MarkerSceneRenderer() = default;
MarkerSceneRenderer::MarkerSceneRenderer(MarkerSceneRenderer&&) noexcept = default;
MarkerSceneRenderer& MarkerSceneRenderer::operator=(MarkerSceneRenderer&&) noexcept = default;

MarkerSceneRenderer::MarkerSceneRenderer(const estimation::CameraModel& camera,
                                         std::vector<MarkedRobot> robots,
                                         const CameraRenderOptions& options)
    : camera_(camera),
      robots_(std::move(robots)),
      options_(options),
      scene_(std::make_unique<Scene>()) {
  scene_->rng = cv::RNG(options.seed);
  const float white = static_cast<float>(options.white_albedo);
  const float black = static_cast<float>(options.black_albedo);
  for (const MarkedRobot& robot : robots_) {
    const MarkerLayout& layout = robot.layout;
    if (!layout.IsFlat()) {
      throw std::invalid_argument("MarkerSceneRenderer: layout '" + layout.name +
                                  "' is not flat (markers must lie on its z = 0 plane)");
    }
    Pad pad;
    pad.T_W_L = robot.T_W_F * layout.T_L_F.inverse();
    float lo[2] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
    float hi[2] = {-lo[0], -lo[1]};
    const int cells = estimation::MarkerCellsWithBorder(layout.dictionary);
    const int side_texels = cells * kTexelsPerCell;
    for (const estimation::MarkerPlacement& m : layout.markers) {
      PadMarker pm;
      pm.centre_L = m.T_L_A.translation().head<2>().cast<float>();
      pm.R_L_A = m.T_L_A.linear().topLeftCorner<2, 2>().cast<float>();
      const cv::Mat marker = estimation::DrawMarkerImage(layout.dictionary, m.id, side_texels);
      cv::Mat padded;
      const int margin = kMarginCells * kTexelsPerCell;
      cv::copyMakeBorder(marker, padded, margin, margin, margin, margin, cv::BORDER_CONSTANT,
                         cv::Scalar(255));
      cv::Mat albedo;
      padded.convertTo(albedo, CV_32F, (white - black) / 255.0, black);
      pm.texture.texel_m = layout.marker_size_m / side_texels;
      pm.texture.Build(albedo, 8, kTexelsPerCell);  // level 0: one value a cell
      pm.half_texture_m =
          static_cast<float>(0.5 * layout.marker_size_m + margin * pm.texture.texel_m);
      pm.corner_offset_texels = static_cast<float>(margin);
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3d c = m.T_L_A * estimation::MarkerCornerInA(k, layout.marker_size_m);
        for (int a = 0; a < 2; ++a) {
          lo[a] = std::min(lo[a], static_cast<float>(c[a]));
          hi[a] = std::max(hi[a], static_cast<float>(c[a]));
        }
      }
      pad.markers.push_back(std::move(pm));
    }
    for (int a = 0; a < 2; ++a) {
      pad.pad_min[a] = lo[a] - static_cast<float>(options.quiet_zone_m);
      pad.pad_max[a] = hi[a] + static_cast<float>(options.quiet_zone_m);
      pad.plate_min[a] = pad.pad_min[a] - static_cast<float>(options.plate_margin_m);
      pad.plate_max[a] = pad.pad_max[a] + static_cast<float>(options.plate_margin_m);
    }
    pad.BuildGrid();
    scene_->pads.push_back(std::move(pad));
  }
  scene_->ground.Build(MakeGroundTexture(options.seed), 8);
  for (const internal::MipLevel& level : scene_->ground.views) {
    // The ground wraps by masking, and its rows are found by shifting.
    if (!std::has_single_bit(static_cast<unsigned>(level.cols)) ||
        !std::has_single_bit(static_cast<unsigned>(level.rows)) || level.stride_shift < 0) {
      throw std::logic_error("MarkerSceneRenderer: the ground texture's sizes must be powers of 2");
    }
  }
  scene_->ground.texel_m = options.ground_texel_m;
  const CameraIntrinsics& intrinsics = camera_.intrinsics();
  const float f = static_cast<float>(0.5 * (intrinsics.fx_px + intrinsics.fy_px));
  for (Pad& pad : scene_->pads) {
    for (PadMarker& m : pad.markers) {
      m.inverse_texel = static_cast<float>(1.0 / m.texture.texel_m);
      pad.inverse_f_texel = m.inverse_texel / f;  // the layout's markers share their texel size
    }
  }

  // Ray of every pixel, by OpenCV's own undistortion (iterated to 1e-6 px).
  const CameraIntrinsics& k = camera_.intrinsics();
  const cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
  const cv::Mat D(1, 5, CV_64F, const_cast<double*>(k.distortion.data()));
  std::vector<cv::Point2d> pixels, rays;
  pixels.reserve(static_cast<std::size_t>(k.width_px) * k.height_px);
  for (int v = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u) pixels.emplace_back(u, v);
  }
  cv::undistortPoints(pixels, rays, K, D, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-6));
  scene_->ray_x.create(k.height_px, k.width_px, CV_32F);
  scene_->ray_y.create(k.height_px, k.width_px, CV_32F);
  scene_->ray_norm15.create(k.height_px, k.width_px, CV_32F);
  for (int v = 0, i = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u, ++i) {
      const float x = static_cast<float>(rays[i].x), y = static_cast<float>(rays[i].y);
      scene_->ray_x.at<float>(v, u) = x;
      scene_->ray_y.at<float>(v, u) = y;
      const float norm = std::sqrt(x * x + y * y + 1.0f);
      scene_->ray_norm15.at<float>(v, u) = norm * std::sqrt(norm);
    }
  }
  scene_->ray_x_increasing = true;
  for (int v = 0; v < k.height_px; ++v) {
    const float* x = scene_->ray_x.ptr<float>(v);
    const float* y = scene_->ray_y.ptr<float>(v);
    const auto [y_min, y_max] = std::minmax_element(y, y + k.width_px);
    scene_->row_y_min.push_back(*y_min);
    scene_->row_y_max.push_back(*y_max);
    for (int u = 1; u < k.width_px; ++u) scene_->ray_x_increasing &= x[u - 1] < x[u];
  }
  // Four images' worth of noise: rows of a frame start at independent random offsets.
  scene_->noise_table.resize(static_cast<std::size_t>(4 * k.width_px) * k.height_px);
  cv::Mat table(1, static_cast<int>(scene_->noise_table.size()), CV_32F,
                scene_->noise_table.data());
  scene_->rng.fill(table, cv::RNG::NORMAL, 0.0, 1.0);
}

cv::Mat MarkerSceneRenderer::Render(const Eigen::Isometry3d& T_W_D, const RenderEffects& effects) {
  StartFrame(T_W_D, effects);
  return RenderPixels({}, /*whole=*/true);
}

cv::Mat MarkerSceneRenderer::RenderRegions(const Eigen::Isometry3d& T_W_D,
                                           const RenderEffects& effects,
                                           std::span<const cv::Rect> regions) {
  StartFrame(T_W_D, effects);
  return RenderPixels(regions, /*whole=*/false);
}

cv::Mat MarkerSceneRenderer::RenderLastFrameWhole() { return RenderPixels({}, /*whole=*/true); }

void MarkerSceneRenderer::StartFrame(const Eigen::Isometry3d& T_W_D, const RenderEffects& effects) {
  Scene& scene = *scene_;
  scene.last_T_W_D = T_W_D;
  scene.last_effects = effects;
  // Every row's read-noise offset is drawn, rendered or not, so that a region's noise is the
  // whole image's there and the random stream does not depend on the regions.
  const int height = camera_.intrinsics().height_px;
  const int table_rows = static_cast<int>(scene.noise_table.size()) - camera_.intrinsics().width_px;
  scene.row_noise_offset.assign(height, 0);
  if (options_.noise_sigma_dn > 0.0) {
    for (int& offset : scene.row_noise_offset) offset = scene.rng.uniform(0, table_rows);
  }
}

namespace {

// The rectangle grown by `by` pixels on every side, within `bounds`.
cv::Rect Grown(const cv::Rect& r, int by, const cv::Rect& bounds) {
  return cv::Rect(r.x - by, r.y - by, r.width + 2 * by, r.height + 2 * by) & bounds;
}

}  // namespace

cv::Mat MarkerSceneRenderer::RenderPixels(std::span<const cv::Rect> regions, bool whole_asked) {
  const CameraIntrinsics& k = camera_.intrinsics();
  Scene& scene = *scene_;
  const Eigen::Isometry3d& T_W_D = scene.last_T_W_D;
  const RenderEffects& effects = scene.last_effects;
  const Eigen::Isometry3d T_Copt_W = (T_W_D * camera_.mount().T_D_Copt()).inverse();
  std::vector<PlaneInCamera>& pad_planes = scene.pad_planes;
  pad_planes.clear();
  scene.plate_x.clear();
  for (const Pad& pad : scene.pads) {
    const Eigen::Isometry3d T_Copt_L = T_Copt_W * pad.T_W_L;
    pad_planes.push_back(ToCamera(T_Copt_L));
    const PlateOutline outline = OutlineOnRayPlane(T_Copt_L, pad);
    for (int v = 0; v < k.height_px; ++v) {
      scene.plate_x.push_back(PlateXOnRow(outline, scene.row_y_min[v], scene.row_y_max[v]));
    }
  }
  Eigen::Isometry3d T_W_G = Eigen::Isometry3d::Identity();
  T_W_G.translation().z() = options_.ground_z_W_m;

  FrameShading frame;
  frame.ground = ToCamera(T_Copt_W * T_W_G);
  const float f = static_cast<float>(0.5 * (k.fx_px + k.fy_px));
  frame.white = static_cast<float>(options_.white_albedo);
  frame.plate = static_cast<float>(options_.plate_albedo);
  frame.gain = static_cast<float>(255.0 * effects.exposure_gain);
  frame.ground_inverse_texel = static_cast<float>(1.0 / scene.ground.texel_m);
  frame.ground_inverse_f_texel = frame.ground_inverse_texel / f;
  scene.radiance.create(k.height_px, k.width_px, CV_32F);
  scene.blurred.create(k.height_px, k.width_px, CV_32F);

  // Beyond 3 sigma the kernel's weights are below 1 %: at the default 0.5 px a 3-tap kernel
  // instead of OpenCV's 5-tap default for float images.
  const int optics_half =
      options_.optics_blur_px > 0.0
          ? std::max(1, static_cast<int>(std::ceil(3.0 * options_.optics_blur_px)))
          : 0;
  const cv::Mat streak =
      effects.T_W_D_exposure_start
          ? scene.MotionBlurKernel(camera_, T_W_D, *effects.T_W_D_exposure_start, frame.ground)
          : cv::Mat();
  const int streak_half = streak.empty() ? 0 : streak.rows / 2;

  // The rectangles asked for; the whole image also when the streak's kernel is large enough
  // that OpenCV might filter it by DFT (not pixel by pixel, so not exact in a region).
  const cv::Rect image_rect(0, 0, k.width_px, k.height_px);
  constexpr int kLargestRegionStreakHalf = 3;
  const bool whole = whole_asked || streak_half > kLargestRegionStreakHalf;
  std::vector<cv::Rect>& asked = scene.asked;
  asked.clear();
  if (whole) {
    asked.push_back(image_rect);
  } else {
    for (const cv::Rect& r : regions) {
      if (const cv::Rect clipped = r & image_rect; !clipped.empty()) asked.push_back(clipped);
    }
  }

  // Shaded: each rectangle grown by what its filters read around it.
  std::vector<RowSegment>& segments = scene.segments;
  segments.clear();
  for (const cv::Rect& r : asked) {
    const cv::Rect shaded = Grown(r, optics_half + streak_half, image_rect);
    for (int v = shaded.y; v < shaded.y + shaded.height; ++v) {
      segments.push_back({v, shaded.x, shaded.x + shaded.width});
    }
  }
  auto shade_segments = [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      const RowSegment& s = segments[i];
      scene.ShadeRow(s.v, s.u_begin, s.u_end, frame, scene.radiance.ptr<float>(s.v));
    }
  };
  const cv::Range all_segments(0, static_cast<int>(segments.size()));
  if (options_.parallel) {
    cv::parallel_for_(all_segments, shade_segments);
  } else {
    shade_segments(all_segments);
  }

  // The filters, each on a region of the whole buffer (OpenCV reads the pixels around it, and
  // replicates only at the image's own border), all of one before the next: regions overlap.
  cv::Mat* out = &scene.radiance;
  if (optics_half > 0) {
    for (const cv::Rect& r : asked) {
      const cv::Rect g = Grown(r, streak_half, image_rect);
      cv::Mat dst = scene.blurred(g);
      cv::GaussianBlur(scene.radiance(g), dst, cv::Size(2 * optics_half + 1, 2 * optics_half + 1),
                       options_.optics_blur_px, 0.0, cv::BORDER_REPLICATE);
    }
    out = &scene.blurred;
  }
  if (!streak.empty()) {
    cv::Mat& from = *out;
    cv::Mat& to = out == &scene.blurred ? scene.radiance : scene.blurred;
    for (const cv::Rect& r : asked) {
      cv::Mat dst = to(r);
      cv::filter2D(from(r), dst, -1, streak, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
    }
    out = &to;
  }

  // Read noise (rows of the drawn-once table from the frame's offsets), rounding and saturation
  // to 8 bits in one pass.
  cv::Mat image =
      whole ? cv::Mat(image_rect.size(), CV_8U) : cv::Mat::zeros(image_rect.size(), CV_8U);
  const float sigma = static_cast<float>(options_.noise_sigma_dn);
  for (const cv::Rect& r : asked) {
    const int u_begin = r.x, u_end = r.x + r.width;  // locals: the byte stores could alias
    for (int v = r.y; v < r.y + r.height; ++v) {
      const float* in = out->ptr<float>(v);
      uchar* px = image.ptr<uchar>(v);
      if (sigma > 0.0f) {
        const float* noise = scene.noise_table.data() + scene.row_noise_offset[v];
        for (int u = u_begin; u < u_end; ++u) px[u] = ToByte(in[u] + sigma * noise[u]);
      } else {
        for (int u = u_begin; u < u_end; ++u) px[u] = ToByte(in[u]);
      }
    }
  }
  return image;
}

std::vector<estimation::MarkerDetection> MarkerSceneRenderer::VisibleMarkers(
    const Eigen::Isometry3d& T_W_D) const {
  const CameraIntrinsics& k = camera_.intrinsics();
  const cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
  const cv::Mat D(1, 5, CV_64F, const_cast<double*>(k.distortion.data()));
  const Eigen::Isometry3d T_Copt_W = (T_W_D * camera_.mount().T_D_Copt()).inverse();
  std::vector<estimation::MarkerDetection> visible;
  for (const MarkedRobot& robot : robots_) {
    for (const estimation::MarkerPlacement& m : robot.layout.markers) {
      std::vector<cv::Point3d> corners_Copt;
      bool in_front = true;
      for (const Eigen::Vector3d& p_F : robot.layout.CornersInF(m)) {
        const Eigen::Vector3d p = T_Copt_W * (robot.T_W_F * p_F);
        in_front = in_front && p.z() > 0.05;
        corners_Copt.emplace_back(p.x(), p.y(), p.z());
      }
      if (!in_front) continue;
      std::vector<cv::Point2d> uv;
      cv::projectPoints(corners_Copt, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, uv);
      estimation::MarkerDetection d;
      d.dictionary = robot.layout.dictionary;
      d.id = m.id;
      bool inside = true;
      for (int c = 0; c < 4; ++c) {
        inside = inside && uv[c].x >= 0.0 && uv[c].y >= 0.0 && uv[c].x <= k.width_px - 1.0 &&
                 uv[c].y <= k.height_px - 1.0;
        d.corners_px[c] = {uv[c].x, uv[c].y};
      }
      if (inside) visible.push_back(d);
    }
  }
  return visible;
}

}  // namespace cbfnav::sim
