#include "cbfnav/sim/mission/camera_pose_source.h"

#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace cbfnav::sim {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::string CameraSensingParams::Validate() const {
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0 && rate_hz <= 1000.0)) {
    return "rate_hz = " + std::to_string(rate_hz) + " is outside (0, 1000]";
  }
  const int capacity = CameraPoseSource::kCapacity;
  if (!(std::isfinite(latency_s) && latency_s >= 0.0 && latency_s * rate_hz < capacity - 1)) {
    return "latency_s = " + std::to_string(latency_s) + " must be >= 0 and below " +
           std::to_string((capacity - 1) / rate_hz) + " s at this rate";
  }
  if (!(std::isfinite(exposure_s) && exposure_s >= 0.0 && exposure_s < 1.0 / rate_hz)) {
    return "exposure_s = " + std::to_string(exposure_s) + " must be in [0, 1/rate_hz)";
  }
  if (base_layout.markers.empty() || target_layout.markers.empty()) {
    return "base_layout and target_layout: both marker layout files must be given";
  }
  if (true_camera && (true_camera->intrinsics().width_px != camera.intrinsics().width_px ||
                      true_camera->intrinsics().height_px != camera.intrinsics().height_px)) {
    return "true_camera: its image size must be the estimator's camera's";
  }
  if (std::string why = tracking.Validate(); !why.empty()) return "tracking." + why;
  if (base_layout.frame != "W") return "base_layout.frame must be W, not '" + base_layout.frame + "'";
  if (target_layout.frame != "T") {
    return "target_layout.frame must be T, not '" + target_layout.frame + "'";
  }
  return {};
}

Eigen::Isometry3d BodyPose(const PlantState& state) {
  Eigen::Isometry3d T_W_D = Eigen::Isometry3d::Identity();
  T_W_D.linear() = state.q_W_D.normalized().toRotationMatrix();
  T_W_D.translation() = state.p_W_D;
  return T_W_D;
}

CameraPoseSource::CameraPoseSource(const CameraSensingParams& params, const World& world)
    : params_(params), world_(&world), clock_(params.rate_hz) {
  if (std::string why = params_.Validate(); !why.empty()) {
    throw std::invalid_argument("camera sensing: " + why);
  }
  Eigen::Isometry3d T_W_T = Eigen::Isometry3d::Identity();
  T_W_T.linear() = world.R_W_T();
  T_W_T.translation() = world.p_W_T();
  std::vector<MarkedRobot> robots = {{params_.base_layout, Eigen::Isometry3d::Identity()},
                                     {params_.target_layout, T_W_T}};
  CameraRenderOptions render = params_.render;
  render.ground_z_W_m = world.params().ground_depth_m;
  // The renderer sees the truth; the localizer below gets only the believed camera.
  renderer_ = std::make_unique<MarkerSceneRenderer>(params_.true_camera.value_or(params_.camera),
                                                    std::move(robots), render);
  localizer_ = std::make_unique<estimation::TrackingLocalizer>(
      params_.camera, std::vector<estimation::MarkerLayout>{params_.base_layout,
                                                            params_.target_layout},
      params_.localizer, params_.tracking);
}

CameraPoseSource::~CameraPoseSource() = default;

void CameraPoseSource::Reset() {
  clock_.Reset();
  head_ = count_ = 0;
  last_T_W_D_.reset();
  render_time_s_ = estimate_time_s_ = 0.0;
  frames_ = full_frames_ = whole_renders_ = 0;
  localizer_->Reset();
  q_W_D_last_frame_.reset();
}

void CameraPoseSource::Seek(SoughtFrames frames) {
  const std::array<bool, 2> sought{frames.base, frames.target};  // the layouts' order
  localizer_->SetSought(sought);
}

std::optional<core::RelativePoseMeasurement> CameraPoseSource::Poll(double t_s,
                                                                    const PlantState& truth) {
  try {
    const Eigen::Isometry3d T_W_D = BodyPose(truth);
    if (clock_.Due(t_s) && count_ < kCapacity) {
      RenderEffects effects;
      if (params_.exposure_s > 0.0 && last_T_W_D_.has_value() && t_s > last_t_s_) {
        // Interpolate back to the start of the exposure from the last plant step's pose.
        const double back = params_.exposure_s / (t_s - last_t_s_);
        Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
        const Eigen::Quaterniond q1(T_W_D.linear()), q0(last_T_W_D_->linear());
        start.linear() = q1.slerp(back, q0).toRotationMatrix();
        start.translation() =
            T_W_D.translation() + back * (last_T_W_D_->translation() - T_W_D.translation());
        effects.T_W_D_exposure_start = start;
      }
      // The body's rotation since the last frame, as the gyroscope integrates it: over one
      // frame (33 ms) the BMI088's noise and turn-on bias move it by under 0.02 degrees, far
      // inside the search regions' margin, so the true rotation stands for it. The translation
      // (at most v_max / rate, 3 mm at 0.1 m/s, about a pixel at 1.5 m) is left to the margin:
      // the companion computer has no velocity it could trust for it without the markers.
      std::optional<estimation::BodyMotion> motion;
      const Eigen::Quaterniond q_W_D = truth.q_W_D.normalized();
      if (q_W_D_last_frame_.has_value()) {
        estimation::BodyMotion m;
        m.q_Dprev_D = q_W_D_last_frame_->conjugate() * q_W_D;
        motion = m;
      }
      q_W_D_last_frame_ = q_W_D;
      const estimation::SearchPlan plan = localizer_->PlanSearch(motion);
      render_regions_.clear();
      const bool render_regions = params_.render_searched_only && !observer_ && !plan.full;
      if (render_regions) {
        for (const std::optional<estimation::SearchRegion>& r : plan.regions) {
          if (r) render_regions_.push_back(estimation::TrackingLocalizer::PixelsRead(*r));
        }
      }
      auto t0 = std::chrono::steady_clock::now();
      const cv::Mat image = render_regions
                                ? renderer_->RenderRegions(T_W_D, effects, render_regions_)
                                : renderer_->Render(T_W_D, effects);
      render_time_s_ += SecondsSince(t0);
      double whole_render_s = 0.0;
      bool rendered_whole = !render_regions;
      const auto render_whole = [&] {
        rendered_whole = true;
        const auto start = std::chrono::steady_clock::now();
        cv::Mat whole = renderer_->RenderLastFrameWhole();
        whole_render_s += SecondsSince(start);
        return whole;
      };
      t0 = std::chrono::steady_clock::now();
      const estimation::LocalizationFrame frame =
          render_regions ? localizer_->Localize(image, t_s, plan, render_whole)
                         : localizer_->Localize(image, t_s, plan);
      estimate_time_s_ += SecondsSince(t0) - whole_render_s;
      render_time_s_ += whole_render_s;
      whole_renders_ += rendered_whole;
      ++frames_;
      full_frames_ += frame.full_frame;
      if (observer_) observer_(image, frame);
      in_flight_[(head_ + count_) % kCapacity] = estimation::ToRelativePoseMeasurement(frame);
      ++count_;
    }
    last_T_W_D_ = T_W_D;
    last_t_s_ = t_s;
  } catch (const std::exception&) {
    // A frame that could not be rendered or estimated is a dropped frame, not a crash.
  }
  if (count_ > 0 && in_flight_[head_].stamp_s + params_.latency_s <= t_s + 5e-7) {
    const core::RelativePoseMeasurement ready = in_flight_[head_];
    head_ = (head_ + 1) % kCapacity;
    --count_;
    return ready;
  }
  return std::nullopt;
}

}  // namespace cbfnav::sim
