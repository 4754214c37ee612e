#include "cbfnav/estimation/tracking_localizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cbfnav::estimation {
namespace {

std::string OutOfRange(const std::string& name, double value, const std::string& range) {
  return name + " = " + std::to_string(value) + " is outside " + range;
}

}  // namespace

std::string TrackingOptions::Validate() const {
  if (full_frame_every < 1 || full_frame_every > 100000) {
    return OutOfRange("full_frame_every", full_frame_every, "[1, 100000]");
  }
  if (search_untracked_every < 1 || search_untracked_every > full_frame_every) {
    return OutOfRange("search_untracked_every", search_untracked_every, "[1, full_frame_every]");
  }
  if (blind_search_frames < 0 || blind_search_frames > 100000) {
    return OutOfRange("blind_search_frames", blind_search_frames, "[0, 100000]");
  }
  if (reacquire_frames < 0 || reacquire_frames > 100000) {
    return OutOfRange("reacquire_frames", reacquire_frames, "[0, 100000]");
  }
  if (!(pad_px >= 0.0 && pad_px <= 1000.0)) return OutOfRange("pad_px", pad_px, "[0, 1000]");
  if (!(pad_fraction >= 0.0 && pad_fraction <= 10.0)) {
    return OutOfRange("pad_fraction", pad_fraction, "[0, 10]");
  }
  if (!(pad_fraction_without_motion >= 0.0 && pad_fraction_without_motion <= 10.0)) {
    return OutOfRange("pad_fraction_without_motion", pad_fraction_without_motion, "[0, 10]");
  }
  if (!(threshold_window_cells > 0.0 && threshold_window_cells <= 20.0)) {
    return OutOfRange("threshold_window_cells", threshold_window_cells, "(0, 20]");
  }
  return {};
}

TrackingLocalizer::TrackingLocalizer(CameraModel camera, std::vector<MarkerLayout> layouts,
                                     const LocalizerOptions& options,
                                     const TrackingOptions& tracking)
    : localizer_(std::move(camera), std::move(layouts), options), tracking_(tracking) {
  if (const std::string why = tracking_.Validate(); !why.empty()) {
    throw std::invalid_argument("TrackingOptions: " + why);
  }
  tracks_.resize(localizer_.layouts().size());
  sought_.assign(tracks_.size(), true);
}

void TrackingLocalizer::SetSought(std::span<const bool> sought) {
  if (sought.size() != tracks_.size()) {
    throw std::invalid_argument("TrackingLocalizer::SetSought: " + std::to_string(sought.size()) +
                                " flags for " + std::to_string(tracks_.size()) + " layouts");
  }
  std::copy(sought.begin(), sought.end(), sought_.begin());  // the same size: no allocation
}

void TrackingLocalizer::Reset() {
  for (Track& t : tracks_) t = Track{};
  frames_since_full_ = kFullSearchDue;
  frames_tracking_nothing_ = 0;
}

std::optional<SearchRegion> TrackingLocalizer::PredictRegion(const MarkerLayout& layout,
                                                             const Eigen::Isometry3d& T_Copt_F,
                                                             double pad_fraction) const {
  const CameraModel& camera = localizer_.camera();
  const CameraIntrinsics& k = camera.intrinsics();
  const int cells = MarkerCellsWithBorder(layout.dictionary);
  // A corner grown by one cell away from the marker's centre: the quiet zone's corner.
  const double grow = 1.0 + 2.0 / cells;
  double lo_u = std::numeric_limits<double>::max(), lo_v = lo_u, hi_u = -lo_u, hi_v = -lo_u;
  double min_side_px = std::numeric_limits<double>::max();
  for (const MarkerPlacement& m : layout.markers) {
    const std::array<Eigen::Vector3d, 4> corners_F = layout.CornersInF(m);
    const Eigen::Vector3d centre_F =
        0.25 * (corners_F[0] + corners_F[1] + corners_F[2] + corners_F[3]);
    std::array<Eigen::Vector2d, 4> uv, uv_grown;
    bool in_front = true;
    for (int c = 0; c < 4 && in_front; ++c) {
      const auto p = camera.ProjectUnbounded(T_Copt_F * corners_F[c]);
      const auto q =
          camera.ProjectUnbounded(T_Copt_F * (centre_F + grow * (corners_F[c] - centre_F)));
      in_front = p.has_value() && q.has_value();
      if (in_front) {
        uv[c] = *p;
        uv_grown[c] = *q;
      }
    }
    if (!in_front) continue;
    double m_lo_u = uv_grown[0].x(), m_hi_u = m_lo_u, m_lo_v = uv_grown[0].y(), m_hi_v = m_lo_v;
    for (const Eigen::Vector2d& p : uv_grown) {
      m_lo_u = std::min(m_lo_u, p.x());
      m_hi_u = std::max(m_hi_u, p.x());
      m_lo_v = std::min(m_lo_v, p.y());
      m_hi_v = std::max(m_hi_v, p.y());
    }
    if (m_hi_u < 0.0 || m_hi_v < 0.0 || m_lo_u > k.width_px - 1.0 || m_lo_v > k.height_px - 1.0) {
      continue;  // this marker is predicted outside the image
    }
    lo_u = std::min(lo_u, m_lo_u);
    hi_u = std::max(hi_u, m_hi_u);
    lo_v = std::min(lo_v, m_lo_v);
    hi_v = std::max(hi_v, m_hi_v);
    for (int c = 0; c < 4; ++c) min_side_px = std::min(min_side_px, (uv[c] - uv[(c + 1) % 4]).norm());
  }
  if (hi_u < lo_u) return std::nullopt;
  const double pad = tracking_.pad_px + pad_fraction * std::max(hi_u - lo_u, hi_v - lo_v);
  const int x0 = std::max(0, static_cast<int>(std::floor(lo_u - pad)));
  const int y0 = std::max(0, static_cast<int>(std::floor(lo_v - pad)));
  const int x1 = std::min(k.width_px, static_cast<int>(std::ceil(hi_u + pad)) + 1);
  const int y1 = std::min(k.height_px, static_cast<int>(std::ceil(hi_v + pad)) + 1);
  if (x1 - x0 < 8 || y1 - y0 < 8) return std::nullopt;
  SearchRegion region;
  region.x_px = x0;
  region.y_px = y0;
  region.width_px = x1 - x0;
  region.height_px = y1 - y0;
  // Allow the marker to shrink by 40 % before the next prediction catches up.
  region.min_side_px = std::max(4.0, 0.6 * min_side_px);
  const double cell_px = min_side_px / cells;
  region.threshold_window_px =
      std::clamp(static_cast<int>(std::lround(tracking_.threshold_window_cells * cell_px)), 5, 31) |
      1;
  return region;
}

SearchPlan TrackingLocalizer::PlanSearch(const std::optional<BodyMotion>& motion) const {
  const std::vector<MarkerLayout>& layouts = localizer_.layouts();
  bool all_sought_active = true, sought_recently_lost = false, any_sought = false;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Track& t = tracks_[i];
    any_sought |= sought_[i];
    if (!sought_[i] || t.active) continue;
    all_sought_active = false;
    sought_recently_lost |= t.frames_since_valid <= tracking_.reacquire_frames;
  }
  const bool blind = any_sought && frames_tracking_nothing_ > 0 &&
                     frames_tracking_nothing_ <= tracking_.blind_search_frames;
  const int every =
      all_sought_active ? tracking_.full_frame_every : tracking_.search_untracked_every;
  SearchPlan plan;
  plan.full = sought_recently_lost || blind || frames_since_full_ + 1 >= every;
  if (plan.full) return plan;
  // The layout now, from its pose at the previous frame and the body's motion since:
  // T_Copt_F = T_Copt_D T_D_Dprev T_Dprev_Copt T_Coptprev_F.
  Eigen::Isometry3d T_Dprev_D = Eigen::Isometry3d::Identity();
  if (motion) {
    T_Dprev_D.linear() = motion->q_Dprev_D.normalized().toRotationMatrix();
    T_Dprev_D.translation() = motion->p_Dprev_D;
  }
  const Eigen::Isometry3d T_D_Copt = localizer_.camera().mount().T_D_Copt();
  const Eigen::Isometry3d T_Copt_Coptprev = T_D_Copt.inverse() * T_Dprev_D.inverse() * T_D_Copt;
  const double pad = motion ? tracking_.pad_fraction : tracking_.pad_fraction_without_motion;
  plan.regions.resize(layouts.size());
  for (std::size_t i = 0; i < layouts.size(); ++i) {
    if (!tracks_[i].active) continue;
    plan.regions[i] = PredictRegion(layouts[i], T_Copt_Coptprev * tracks_[i].T_Copt_F, pad);
    if (!plan.regions[i]) {  // predicted out of view: lost
      plan.full = true;
      plan.regions.clear();
      return plan;
    }
  }
  return plan;
}

LocalizationFrame TrackingLocalizer::Localize(const cv::Mat& image, double stamp_s,
                                              const std::optional<BodyMotion>& motion) {
  return Localize(image, stamp_s, PlanSearch(motion));
}

LocalizationFrame TrackingLocalizer::Localize(const cv::Mat& image, double stamp_s,
                                              const SearchPlan& plan, const WholeImage& whole) {
  const std::vector<MarkerLayout>& layouts = localizer_.layouts();
  bool full = plan.full;
  LocalizationFrame frame;
  double tracked_detect_us = 0.0;
  if (!full) {
    frame = localizer_.LocalizeInRegions(image, stamp_s, plan.regions);
    tracked_detect_us = frame.detect_us;
    for (std::size_t i = 0; i < layouts.size(); ++i) {
      full = full || (tracks_[i].active && !frame.layouts[i].valid());  // lost: search all
    }
  }
  if (full) {
    frame = plan.full || !whole ? localizer_.Localize(image, stamp_s)
                                : localizer_.Localize(whole(), stamp_s);
    frame.detect_us += tracked_detect_us;  // the failed tracked search cost time too
    frames_since_full_ = 0;
  } else {
    ++frames_since_full_;
  }
  const bool any_valid = std::any_of(frame.layouts.begin(), frame.layouts.end(),
                                     [](const LayoutPoseEstimate& e) { return e.valid(); });
  frames_tracking_nothing_ = any_valid ? 0 : std::min(frames_tracking_nothing_ + 1, 1 << 20);
  for (std::size_t i = 0; i < layouts.size(); ++i) {
    const LayoutPoseEstimate& e = frame.layouts[i];
    tracks_[i].active = e.valid();
    tracks_[i].frames_since_valid = e.valid() ? 0 : std::min(tracks_[i].frames_since_valid + 1, 1 << 20);
    if (e.valid()) {
      tracks_[i].T_Copt_F.linear() = e.q_Copt_F.normalized().toRotationMatrix();
      tracks_[i].T_Copt_F.translation() = e.p_Copt_F;
    }
  }
  return frame;
}

}  // namespace cbfnav::estimation
