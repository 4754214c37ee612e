#include "cbfnav/sim/camera/marker_scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace cbfnav::sim {
namespace {

using estimation::CameraIntrinsics;
using estimation::MarkerLayout;

constexpr int kTexelsPerCell = 16;  // marker cells are drawn exactly, 16 texels each
constexpr int kMarginCells = 2;     // white texels around each marker texture, for the mipmaps

// A float albedo image and its pyramid (cv::pyrDown: texel j of level k is centred on
// level-0 continuous coordinate 2^k j + 0.5).
struct MipTexture {
  std::vector<cv::Mat> levels;  // CV_32F
  double texel_m = 0.0;         // level-0 texel size

  void Build(const cv::Mat& level0, int min_size) {
    levels = {level0};
    while (std::min(levels.back().cols, levels.back().rows) >= 2 * min_size) {
      cv::Mat next;
      cv::pyrDown(levels.back(), next);
      levels.push_back(next);
    }
  }
};

float Bilinear(const cv::Mat& m, float x, float y, bool wrap) {
  const int x0 = static_cast<int>(std::floor(x));
  const int y0 = static_cast<int>(std::floor(y));
  const float fx = x - x0, fy = y - y0;
  auto at = [&](int xi, int yi) {
    if (wrap) {  // power-of-two sizes (the ground texture): wrap by masking
      xi &= m.cols - 1;
      yi &= m.rows - 1;
    } else {
      xi = std::clamp(xi, 0, m.cols - 1);
      yi = std::clamp(yi, 0, m.rows - 1);
    }
    return m.ptr<float>(yi)[xi];
  };
  const float top = at(x0, y0) + fx * (at(x0 + 1, y0) - at(x0, y0));
  const float bottom = at(x0, y0 + 1) + fx * (at(x0 + 1, y0 + 1) - at(x0, y0 + 1));
  return top + fy * (bottom - top);
}

// log2 to ~0.01 (enough to pick a mip level): exponent bits plus a quadratic in the mantissa.
float FastLog2(float x) {
  int exponent = 0;
  const float m = std::frexp(x, &exponent);  // x = m 2^e, m in [0.5, 1)
  return static_cast<float>(exponent) - 2.0f + m * (4.0f - 1.3333333f * m) - 0.6666667f;
}

// Trilinear lookup at level-0 continuous texel coordinates (cx, cy) for a pixel footprint of
// `footprint_texels` level-0 texels. The level is chosen one finer than the footprint (texels
// of half a pixel): plain trilinear mipmapping blurs edges by about a pixel, more than a real
// lens and pixel do, which biases sub-pixel corners inward.
float Sample(const MipTexture& t, float cx, float cy, float footprint_texels, bool wrap) {
  constexpr float kLodBias = -1.0f;
  const float level = std::clamp(FastLog2(std::max(footprint_texels, 1e-6f)) + kLodBias, 0.0f,
                                 static_cast<float>(t.levels.size() - 1));
  const int l0 = static_cast<int>(level);
  const int l1 = std::min(l0 + 1, static_cast<int>(t.levels.size()) - 1);
  auto at_level = [&](int l) {
    const float scale = 1.0f / static_cast<float>(1 << l);
    return Bilinear(t.levels[l], (cx - 0.5f) * scale, (cy - 0.5f) * scale, wrap);
  };
  const float a = at_level(l0);
  if (l1 == l0) return a;
  return a + (level - l0) * (at_level(l1) - a);
}

struct PadMarker {
  Eigen::Vector2f centre_L;
  Eigen::Matrix2f R_L_A;  // in-plane rotation of the marker frame
  float half_texture_m = 0.0f;
  float corner_offset_texels = 0.0f;  // continuous coordinate of the marker edge
  MipTexture texture;
};

struct Pad {
  Eigen::Isometry3d T_W_L;
  float pad_min[2], pad_max[2];      // white quiet zone, in L
  float plate_min[2], plate_max[2];  // dark robot top, in L
  std::vector<PadMarker> markers;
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
  cv::Mat ray_x, ray_y;  // CV_32F: normalized ray [x, y, 1] of each pixel in Copt
  cv::RNG rng;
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
      pm.texture.Build(albedo, 8);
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
    scene_->pads.push_back(std::move(pad));
  }
  scene_->ground.Build(MakeGroundTexture(options.seed), 8);
  scene_->ground.texel_m = options.ground_texel_m;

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
  for (int v = 0, i = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u, ++i) {
      scene_->ray_x.at<float>(v, u) = static_cast<float>(rays[i].x);
      scene_->ray_y.at<float>(v, u) = static_cast<float>(rays[i].y);
    }
  }
}

cv::Mat MarkerSceneRenderer::Render(const Eigen::Isometry3d& T_W_D, const RenderEffects& effects) {
  const CameraIntrinsics& k = camera_.intrinsics();
  const Eigen::Isometry3d T_Copt_W = (T_W_D * camera_.mount().T_D_Copt()).inverse();
  std::vector<PlaneInCamera> pad_planes;
  for (const Pad& pad : scene_->pads) pad_planes.push_back(ToCamera(T_Copt_W * pad.T_W_L));
  Eigen::Isometry3d T_W_G = Eigen::Isometry3d::Identity();
  T_W_G.translation().z() = options_.ground_z_W_m;
  const PlaneInCamera ground = ToCamera(T_Copt_W * T_W_G);

  const float f = static_cast<float>(0.5 * (k.fx_px + k.fy_px));
  const float white = static_cast<float>(options_.white_albedo);
  const float plate = static_cast<float>(options_.plate_albedo);
  const float gain = static_cast<float>(255.0 * effects.exposure_gain);
  const Scene& scene = *scene_;
  cv::Mat radiance(k.height_px, k.width_px, CV_32F);

  auto shade_rows = [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const float* rx = scene.ray_x.ptr<float>(v);
      const float* ry = scene.ray_y.ptr<float>(v);
      float* out = radiance.ptr<float>(v);
      for (int u = 0; u < k.width_px; ++u) {
        const Eigen::Vector3f r(rx[u], ry[u], 1.0f);
        const float r_norm = r.norm();
        float best = std::numeric_limits<float>::max();
        float albedo = 0.4f;  // nothing hit (horizon): overcast sky seen through haze
        auto footprint_m = [&](float lambda, float n_r) {
          return lambda * r_norm / (f * std::sqrt(std::abs(n_r) / r_norm));
        };
        for (std::size_t p = 0; p < scene.pads.size(); ++p) {
          const PlaneInCamera& plane = pad_planes[p];
          const float n_r = plane.n.dot(r);
          if (std::abs(n_r) < 1e-6f) continue;
          const float lambda = plane.n_o / n_r;
          if (!(lambda > 0.0f) || lambda >= best) continue;
          const float s1 = lambda * plane.e1.dot(r) - plane.e1_o;
          const float s2 = lambda * plane.e2.dot(r) - plane.e2_o;
          const Pad& pad = scene.pads[p];
          if (s1 < pad.plate_min[0] || s1 > pad.plate_max[0] || s2 < pad.plate_min[1] ||
              s2 > pad.plate_max[1]) {
            continue;
          }
          best = lambda;
          if (s1 < pad.pad_min[0] || s1 > pad.pad_max[0] || s2 < pad.pad_min[1] ||
              s2 > pad.pad_max[1]) {
            albedo = plate;
            continue;
          }
          albedo = white;
          for (const PadMarker& m : pad.markers) {
            const Eigen::Vector2f a = m.R_L_A.transpose() * (Eigen::Vector2f(s1, s2) - m.centre_L);
            if (std::abs(a.x()) > m.half_texture_m || std::abs(a.y()) > m.half_texture_m) continue;
            const float texel = static_cast<float>(m.texture.texel_m);
            // Marker frame A: x right, y toward the printed bottom = texture column, row.
            const float cx = (a.x() + m.half_texture_m) / texel;
            const float cy = (a.y() + m.half_texture_m) / texel;
            albedo = Sample(m.texture, cx, cy, footprint_m(lambda, n_r) / texel, false);
            break;
          }
        }
        if (best == std::numeric_limits<float>::max()) {
          const float n_r = ground.n.dot(r);
          const float lambda = std::abs(n_r) > 1e-6f ? ground.n_o / n_r : -1.0f;
          if (lambda > 0.0f) {
            const float texel = static_cast<float>(scene.ground.texel_m);
            const float s1 = lambda * ground.e1.dot(r) - ground.e1_o;
            const float s2 = lambda * ground.e2.dot(r) - ground.e2_o;
            albedo = Sample(scene.ground, s1 / texel, s2 / texel, footprint_m(lambda, n_r) / texel,
                            true);
          }
        }
        out[u] = albedo * gain;
      }
    }
  };
  if (options_.parallel) {
    cv::parallel_for_(cv::Range(0, k.height_px), shade_rows);
  } else {
    shade_rows(cv::Range(0, k.height_px));
  }

  if (options_.optics_blur_px > 0.0) {
    cv::GaussianBlur(radiance, radiance, cv::Size(0, 0), options_.optics_blur_px, 0.0,
                     cv::BORDER_REPLICATE);
  }
  if (effects.T_W_D_exposure_start) {
    // Streak of the surface point on the principal ray (a robot's top or the ground) between
    // exposure start and mid-exposure, doubled for the whole exposure and centred on the mid
    // pose. One streak for the whole image: exact for pure translation over a flat scene.
    const Eigen::Isometry3d T_W_Copt = T_W_D * camera_.mount().T_D_Copt();
    const Eigen::Isometry3d T_Copt0_W =
        (*effects.T_W_D_exposure_start * camera_.mount().T_D_Copt()).inverse();
    float depth = std::abs(ground.n.z()) > 1e-6f ? ground.n_o / ground.n.z() : -1.0f;
    for (std::size_t p = 0; p < scene.pads.size(); ++p) {
      const PlaneInCamera& plane = pad_planes[p];
      if (std::abs(plane.n.z()) < 1e-6f) continue;
      const float lambda = plane.n_o / plane.n.z();
      const float s1 = lambda * plane.e1.z() - plane.e1_o, s2 = lambda * plane.e2.z() - plane.e2_o;
      const Pad& pad = scene.pads[p];
      if (lambda > 0.0f && (depth <= 0.0f || lambda < depth) && s1 >= pad.plate_min[0] &&
          s1 <= pad.plate_max[0] && s2 >= pad.plate_min[1] && s2 <= pad.plate_max[1]) {
        depth = lambda;
      }
    }
    if (depth > 0.0f) {
      const Eigen::Vector3d hit_W = T_W_Copt * Eigen::Vector3d(0, 0, depth);
      const Eigen::Vector3d p0 = T_Copt0_W * hit_W;
      if (p0.z() > 0.01) {
        const Eigen::Vector2d streak =
            2.0 * (Eigen::Vector2d(k.fx_px * p0.x() / p0.z(), k.fy_px * p0.y() / p0.z()));
        const int half = static_cast<int>(std::ceil(0.5 * streak.norm()));
        if (half >= 1) {
          cv::Mat kernel = cv::Mat::zeros(2 * half + 1, 2 * half + 1, CV_32F);
          const cv::Point2d c(half, half), d(0.5 * streak.x(), 0.5 * streak.y());
          cv::line(kernel, c - d, c + d, cv::Scalar(1.0), 1, cv::LINE_AA);
          kernel /= cv::sum(kernel)[0];
          cv::filter2D(radiance, radiance, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
        }
      }
    }
  }
  if (options_.noise_sigma_dn > 0.0) {
    cv::Mat noise(radiance.size(), CV_32F);
    scene_->rng.fill(noise, cv::RNG::NORMAL, 0.0, options_.noise_sigma_dn);
    radiance += noise;
  }
  cv::Mat image;
  radiance.convertTo(image, CV_8U);  // rounds and saturates to [0, 255]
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
