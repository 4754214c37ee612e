#include "cbfnav/sim/camera/marker_scene_renderer.h"

#include <algorithm>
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
  float inverse_f_texel = 0.0f;       // 1 / (focal length x texel size)
  MipTexture texture;
};

struct Pad {
  Eigen::Isometry3d T_W_L;
  float pad_min[2], pad_max[2];      // white quiet zone, in L
  float plate_min[2], plate_max[2];  // dark robot top, in L
  std::vector<PadMarker> markers;
  // A grid over the white pad: per cell, the markers (in list order) whose texture square may
  // cover a point of it, so a pixel tests one or two markers instead of all.
  float cell_m = 1.0f;
  int grid_x = 0, grid_y = 0;
  std::vector<int> cell_start;  // grid_x * grid_y + 1 offsets into cell_markers
  std::vector<int> cell_markers;

  void BuildGrid() {
    float half = 0.0f;
    for (const PadMarker& m : markers) half = std::max(half, m.half_texture_m);
    cell_m = std::max(half, 1e-3f);
    grid_x = std::max(1, static_cast<int>(std::ceil((pad_max[0] - pad_min[0]) / cell_m)));
    grid_y = std::max(1, static_cast<int>(std::ceil((pad_max[1] - pad_min[1]) / cell_m)));
    cell_start.assign(1, 0);
    cell_markers.clear();
    for (int gy = 0; gy < grid_y; ++gy) {
      for (int gx = 0; gx < grid_x; ++gx) {
        const float x0 = pad_min[0] + gx * cell_m, y0 = pad_min[1] + gy * cell_m;
        for (int k = 0; k < static_cast<int>(markers.size()); ++k) {
          // The texture square lies within its circumscribed circle: keep the marker when that
          // circle reaches the cell.
          const PadMarker& m = markers[k];
          const float r = m.half_texture_m * 1.4143f;
          const float dx = std::max({x0 - m.centre_L.x(), 0.0f, m.centre_L.x() - x0 - cell_m});
          const float dy = std::max({y0 - m.centre_L.y(), 0.0f, m.centre_L.y() - y0 - cell_m});
          if (dx * dx + dy * dy <= r * r) cell_markers.push_back(k);
        }
        cell_start.push_back(static_cast<int>(cell_markers.size()));
      }
    }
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
  // Standard normal read noise, drawn once; each frame's rows start at random offsets.
  std::vector<float> noise_table;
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
    pad.BuildGrid();
    scene_->pads.push_back(std::move(pad));
  }
  scene_->ground.Build(MakeGroundTexture(options.seed), 8);
  scene_->ground.texel_m = options.ground_texel_m;
  const CameraIntrinsics& intrinsics = camera_.intrinsics();
  const float f = static_cast<float>(0.5 * (intrinsics.fx_px + intrinsics.fy_px));
  for (Pad& pad : scene_->pads) {
    for (PadMarker& m : pad.markers) {
      m.inverse_texel = static_cast<float>(1.0 / m.texture.texel_m);
      m.inverse_f_texel = m.inverse_texel / f;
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
  // Four images' worth of noise: rows of a frame start at independent random offsets.
  scene_->noise_table.resize(static_cast<std::size_t>(4 * k.width_px) * k.height_px);
  cv::Mat table(1, static_cast<int>(scene_->noise_table.size()), CV_32F,
                scene_->noise_table.data());
  scene_->rng.fill(table, cv::RNG::NORMAL, 0.0, 1.0);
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
  const float ground_inverse_texel = static_cast<float>(1.0 / scene.ground.texel_m);
  const float ground_inverse_f_texel = ground_inverse_texel / f;
  cv::Mat radiance(k.height_px, k.width_px, CV_32F);

  auto shade_rows = [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      const float* rx = scene.ray_x.ptr<float>(v);
      const float* ry = scene.ray_y.ptr<float>(v);
      const float* rn15 = scene.ray_norm15.ptr<float>(v);
      float* out = radiance.ptr<float>(v);
      for (int u = 0; u < k.width_px; ++u) {
        const Eigen::Vector3f r(rx[u], ry[u], 1.0f);
        float best = std::numeric_limits<float>::max();
        float albedo = 0.4f;  // nothing hit (horizon): overcast sky seen through haze
        // log2 of the pixel's footprint on a plane hit at distance lambda along the ray, in
        // texels: lambda |r| / (f sqrt(|n.r| / |r|)) / texel.
        auto log2_footprint = [&](float lambda, float n_r, float inverse_f_texel) {
          const float x = lambda * rn15[u] * inverse_f_texel / std::sqrt(std::abs(n_r));
          return FastLog2(std::max(x, 1e-6f));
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
          const int gx = std::min(static_cast<int>((s1 - pad.pad_min[0]) / pad.cell_m), pad.grid_x - 1);
          const int gy = std::min(static_cast<int>((s2 - pad.pad_min[1]) / pad.cell_m), pad.grid_y - 1);
          const int cell = gy * pad.grid_x + gx;
          for (int c = pad.cell_start[cell]; c < pad.cell_start[cell + 1]; ++c) {
            const PadMarker& m = pad.markers[pad.cell_markers[c]];
            const Eigen::Vector2f a = m.R_L_A.transpose() * (Eigen::Vector2f(s1, s2) - m.centre_L);
            if (std::abs(a.x()) > m.half_texture_m || std::abs(a.y()) > m.half_texture_m) continue;
            // Marker frame A: x right, y toward the printed bottom = texture column, row.
            const float cx = (a.x() + m.half_texture_m) * m.inverse_texel;
            const float cy = (a.y() + m.half_texture_m) * m.inverse_texel;
            albedo = Sample(m.texture, cx, cy, log2_footprint(lambda, n_r, m.inverse_f_texel), false);
            break;
          }
        }
        if (best == std::numeric_limits<float>::max()) {
          const float n_r = ground.n.dot(r);
          const float lambda = std::abs(n_r) > 1e-6f ? ground.n_o / n_r : -1.0f;
          if (lambda > 0.0f) {
            const float s1 = lambda * ground.e1.dot(r) - ground.e1_o;
            const float s2 = lambda * ground.e2.dot(r) - ground.e2_o;
            albedo = Sample(scene.ground, s1 * ground_inverse_texel, s2 * ground_inverse_texel,
                            log2_footprint(lambda, n_r, ground_inverse_f_texel), true);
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
    // Beyond 3 sigma the kernel's weights are below 1 %: at the default 0.5 px a 3-tap kernel
    // instead of OpenCV's 5-tap default for float images.
    const int half = std::max(1, static_cast<int>(std::ceil(3.0 * options_.optics_blur_px)));
    cv::GaussianBlur(radiance, radiance, cv::Size(2 * half + 1, 2 * half + 1),
                     options_.optics_blur_px, 0.0, cv::BORDER_REPLICATE);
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
  // Read noise (rows of the drawn-once table from random offsets), rounding and saturation to
  // 8 bits in one pass.
  cv::Mat image(radiance.size(), CV_8U);
  const float sigma = static_cast<float>(options_.noise_sigma_dn);
  const int table_rows = static_cast<int>(scene_->noise_table.size()) - radiance.cols;
  for (int v = 0; v < radiance.rows; ++v) {
    const float* in = radiance.ptr<float>(v);
    uchar* px = image.ptr<uchar>(v);
    if (sigma > 0.0f) {
      const float* noise = scene_->noise_table.data() + scene_->rng.uniform(0, table_rows);
      for (int u = 0; u < radiance.cols; ++u) px[u] = cv::saturate_cast<uchar>(in[u] + sigma * noise[u]);
    } else {
      for (int u = 0; u < radiance.cols; ++u) px[u] = cv::saturate_cast<uchar>(in[u]);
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
