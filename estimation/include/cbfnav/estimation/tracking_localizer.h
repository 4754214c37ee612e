#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <opencv2/core/types.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cbfnav/estimation/marker_localizer.h"

namespace cbfnav::estimation {

/// The body's motion between two camera frames (from the IMU): the body at the new frame seen
/// from the body at the previous one, T_Dprev_D.
struct BodyMotion {
  Eigen::Quaterniond q_Dprev_D = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_Dprev_D = Eigen::Vector3d::Zero();  ///< m
};

/// Region-of-interest tracking.
struct TrackingOptions {
  /// A full-frame search at least every this many frames (1: every frame, i.e. no tracking).
  int full_frame_every = 10;
  /// While some sought layout is not being tracked (not yet seen, or lost), a full-frame search
  /// every this many frames (<= full_frame_every): only such a search can find it.
  int search_untracked_every = 3;
  /// While nothing is tracked and something is sought, every frame is searched whole for this
  /// many frames (a drone climbing off its base, or one that lost every marker, needs a pose
  /// soonest), then every search_untracked_every frames, the frames between searching nothing:
  /// a camera that has seen nothing for this long is not helped by looking every frame.
  int blind_search_frames = 300;
  /// A sought layout lost within this many frames is searched on the full frame every frame: a
  /// layout at the image's edge or under motion blur comes and goes, and each frame it is not
  /// searched is a frame without its pose.
  int reacquire_frames = 15;
  /// The predicted region (the layout's markers grown by their quiet zone) is padded by pad_px
  /// plus pad_fraction of its larger side on every side.
  double pad_px = 8.0;
  double pad_fraction = 0.1;
  /// The fraction without a motion (no IMU): the camera may have turned anywhere in a frame.
  double pad_fraction_without_motion = 0.5;
  /// The threshold window per region, in the predicted cell size (one window instead of the
  /// detector's several: the marker's scale is known).
  double threshold_window_cells = 1.5;

  /// Empty when usable, else which field is out of range and why.
  std::string Validate() const;
};

/// What a frame's search will look at, decided before the image is seen (so that a simulated
/// camera need render only that).
struct SearchPlan {
  bool full = true;  ///< the whole image, every layout
  /// Per layout, when not full: its predicted region (nullopt: not tracked, not searched).
  std::vector<std::optional<SearchRegion>> regions;
};

/// A MarkerLocalizer that follows the layouts from frame to frame: each layout posed in the last
/// frame is predicted into this one from that pose and the body's motion since, and searched
/// only in its padded image region, with its own dictionary and one threshold window matched to
/// its predicted size. A full-frame search runs on the first frame, every full_frame_every frames
/// (every search_untracked_every while a sought layout is not tracked, every frame for
/// reacquire_frames after one was lost), and at once on the same image whenever a tracked layout
/// is not found in its region.
/// Holds the last poses: one instance per camera stream.
class TrackingLocalizer {
 public:
  /// Throws std::invalid_argument for invalid options (and what MarkerLocalizer throws).
  TrackingLocalizer(CameraModel camera, std::vector<MarkerLayout> layouts,
                    const LocalizerOptions& options = {}, const TrackingOptions& tracking = {});

  /// One camera frame. `motion`: the body's motion since the previous call's frame (nullopt:
  /// unknown; the regions are padded by pad_fraction_without_motion instead). Never throws for
  /// a bad image.
  LocalizationFrame Localize(const cv::Mat& image, double stamp_s,
                             const std::optional<BodyMotion>& motion = std::nullopt);

  /// The search the next frame gets, as Localize(image, stamp, motion) would do it.
  SearchPlan PlanSearch(const std::optional<BodyMotion>& motion) const;

  /// The whole image of a frame whose `image` held only the plan's regions.
  using WholeImage = std::function<cv::Mat()>;
  /// One camera frame searched as `plan` says (from PlanSearch, for this frame). When a tracked
  /// layout is lost in its region, the frame is searched whole at once: in `whole()` when given,
  /// else in `image`.
  LocalizationFrame Localize(const cv::Mat& image, double stamp_s, const SearchPlan& plan,
                             const WholeImage& whole = {});

  /// Pixels around a search region that the detector may read (its corner refinement's reach
  /// past a marker's quiet zone, with margin): an image must hold them for the search to be
  /// that of the whole image.
  static constexpr int kRegionReadMarginPx = 2;
  /// The pixels a search of `region` may read: the region grown by kRegionReadMarginPx (not
  /// clipped to the image).
  static cv::Rect PixelsRead(const SearchRegion& region) {
    constexpr int m = kRegionReadMarginPx;
    return {region.x_px - m, region.y_px - m, region.width_px + 2 * m, region.height_px + 2 * m};
  }

  /// Forgets the tracks: the next frame is a full-frame search.
  void Reset();

  /// Which layouts (in the constructor's order) the caller needs now; all until told. A layout
  /// not sought and not tracked does not make frames be searched whole more often: it is still
  /// found by the full-frame search every full_frame_every frames, and then tracked (with none
  /// sought and none tracked, the frames between those searches search nothing). Throws
  /// std::invalid_argument for a size other than the layouts'. Allocates nothing (the mission
  /// calls it every position step).
  void SetSought(std::span<const bool> sought);

  const MarkerLocalizer& localizer() const { return localizer_; }
  const TrackingOptions& tracking() const { return tracking_; }

  /// The region where `layout` at pose (q_Copt_F, p_Copt_F) appears, padded by pad_fraction;
  /// nullopt when none of its markers would be in the image.
  std::optional<SearchRegion> PredictRegion(const MarkerLayout& layout,
                                            const Eigen::Isometry3d& T_Copt_F,
                                            double pad_fraction) const;

 private:
  struct Track {
    bool active = false;
    int frames_since_valid = 1 << 20;  // "never seen"
    Eigen::Isometry3d T_Copt_F = Eigen::Isometry3d::Identity();
  };

  MarkerLocalizer localizer_;
  TrackingOptions tracking_;
  std::vector<Track> tracks_;
  std::vector<bool> sought_;
  static constexpr int kFullSearchDue = 1 << 20;  // the first frame is searched whole
  int frames_since_full_ = kFullSearchDue;
  int frames_tracking_nothing_ = 0;
};

}  // namespace cbfnav::estimation
