#include "corner_edge_fit.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace cbfnav::estimation::internal {
namespace {

constexpr int kMaxSamples = 40;  // edge points per side
constexpr float kStep = 0.25f;   // profile step across the edge, px
constexpr float kMaxReach = 6.0f;
constexpr int kMaxSteps = static_cast<int>(2.0f * kMaxReach / kStep) + 1;

}  // namespace

namespace {

// A line through (x0, y0) with unit direction (vx, vy): the total least squares fit of points.
struct Line {
  float vx = 1.0f, vy = 0.0f, x0 = 0.0f, y0 = 0.0f;
};

Line FitLine(const std::array<cv::Point2f, kMaxSamples>& p, int n) {
  double mx = 0.0, my = 0.0;
  for (int i = 0; i < n; ++i) {
    mx += p[i].x;
    my += p[i].y;
  }
  mx /= n;
  my /= n;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (int i = 0; i < n; ++i) {
    const double dx = p[i].x - mx, dy = p[i].y - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  // Principal axis of the scatter: the direction of least squared perpendicular distance.
  const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  return {static_cast<float>(std::cos(angle)), static_cast<float>(std::sin(angle)),
          static_cast<float>(mx), static_cast<float>(my)};
}

float Median(std::array<float, kMaxSamples>& v, int n) {
  std::nth_element(v.begin(), v.begin() + n / 2, v.begin() + n);
  return v[n / 2];
}

}  // namespace

bool RefineCornersByEdges(const cv::Mat& grey, double cell_px, std::vector<cv::Point2f>* quad) {
  const std::vector<cv::Point2f>& q = *quad;
  const cv::Point2f centre = 0.25f * (q[0] + q[1] + q[2] + q[3]);
  const float reach = static_cast<float>(std::clamp(0.8 * cell_px, 1.5, double{kMaxReach}));
  const int n_steps = static_cast<int>(2.0f * reach / kStep) + 1;
  std::array<float, kMaxSamples * kMaxSteps> profiles;
  std::array<cv::Point2f, kMaxSamples> bases, edge;
  std::array<float, kMaxSamples> lows, highs;
  std::array<Line, 4> lines;
  for (int k = 0; k < 4; ++k) {
    const cv::Point2f a = q[k], b = q[(k + 1) % 4];
    const float length = static_cast<float>(cv::norm(b - a));
    if (length < 6.0f) return false;
    const cv::Point2f t = (b - a) / length;
    cv::Point2f n(-t.y, t.x);
    if ((0.5f * (a + b) - centre).dot(n) < 0.0f) n = -n;  // outward
    // Keep clear of the rounded tips: a margin of the blur reach at each end.
    const float margin = std::max(reach + 1.0f, 0.12f * length);
    const int samples =
        std::clamp(static_cast<int>((length - 2.0f * margin) / 1.0f), 0, kMaxSamples);
    if (samples < 3) return false;
    for (int i = 0; i < samples; ++i) {
      const float s = margin + (length - 2.0f * margin) * (i + 0.5f) / samples;
      bases[i] = a + s * t;
      float lo = 255.0f, hi = 0.0f;
      float* profile = &profiles[i * kMaxSteps];
      for (int j = 0; j < n_steps; ++j) {
        const cv::Point2f p = bases[i] + (-reach + j * kStep) * n;
        profile[j] = BilinearAt(grey, p.x, p.y);
        lo = std::min(lo, profile[j]);
        hi = std::max(hi, profile[j]);
      }
      lows[i] = lo;
      highs[i] = hi;
    }
    const float black = Median(lows, samples);
    const float white = Median(highs, samples);
    if (white - black < 20.0f) return false;
    const float mid = 0.5f * (black + white);
    int found = 0;
    for (int i = 0; i < samples; ++i) {
      // First crossing from the inside (dark) outward: the marker's own edge.
      const float* profile = &profiles[i * kMaxSteps];
      for (int j = 0; j + 1 < n_steps; ++j) {
        const float p0 = profile[j], p1 = profile[j + 1];
        if (p0 < mid && p1 >= mid) {
          const float d = -reach + (j + (mid - p0) / (p1 - p0)) * kStep;
          edge[found++] = bases[i] + d * n;
          break;
        }
      }
    }
    if (found < 3) return false;
    lines[k] = FitLine(edge, found);
  }
  std::array<cv::Point2f, 4> corners;
  for (int k = 0; k < 4; ++k) {
    // Corner k joins side k-1 (q[k-1] -> q[k]) and side k (q[k] -> q[k+1]).
    const Line& l1 = lines[(k + 3) % 4];
    const Line& l2 = lines[k];
    const float det = l1.vx * l2.vy - l1.vy * l2.vx;
    if (std::abs(det) < 1e-3f) return false;
    const float dx = l2.x0 - l1.x0, dy = l2.y0 - l1.y0;
    const float s = (dx * l2.vy - dy * l2.vx) / det;
    corners[k] = cv::Point2f(l1.x0 + s * l1.vx, l1.y0 + s * l1.vy);
    if (cv::norm(corners[k] - q[k]) > 3.0) return false;  // not the same corner: keep ArUco's
  }
  for (int k = 0; k < 4; ++k) (*quad)[k] = corners[k];
  return true;
}

}  // namespace cbfnav::estimation::internal
