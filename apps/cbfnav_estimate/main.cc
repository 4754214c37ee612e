// cbfnav-estimate --image FILE --camera CAMERA.yaml --layout LAYOUT.yaml [--layout ...]
//                 [--save-annotated OUT.png] [--corner-refinement edge-fit|...]
// Prints, as JSON, every detected marker and each layout's refined pose (RMS, covariance).
// Exit status: 0 when every layout has a pose, 1 when some has none, 2 for bad input.

#include <CLI/CLI.hpp>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "cbfnav/estimation/config_error.h"
#include "cbfnav/estimation/marker_localizer.h"

namespace {

using cbfnav::estimation::LayoutPoseEstimate;
// Insertion order, so the output reads top-down: markers, then each layout's pose.
using json = nlohmann::ordered_json;

json Vector(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json Quaternion(const Eigen::Quaterniond& q) {
  return {{"w", q.w()}, {"x", q.x()}, {"y", q.y()}, {"z", q.z()}};
}

json Matrix(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (int r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

json Corners(const cbfnav::estimation::MarkerDetection& d) {
  json corners = json::array();
  for (const auto& c : d.corners_px) corners.push_back({c.x(), c.y()});
  return corners;
}

json LayoutJson(const LayoutPoseEstimate& e) {
  json j{{"layout", e.layout},
         {"frame", e.frame},
         {"valid", e.valid()},
         {"status", cbfnav::estimation::ToString(e.status)},
         {"markers_used", json::array()},
         {"corners_used", e.corners_used},
         {"corners_rejected", e.corners_rejected}};
  for (const auto& m : e.markers) j["markers_used"].push_back(m.id);
  if (e.status == cbfnav::estimation::PoseStatus::kNoMarkers ||
      e.status == cbfnav::estimation::PoseStatus::kTooFewCorners ||
      e.status == cbfnav::estimation::PoseStatus::kInvalidImage ||
      e.status == cbfnav::estimation::PoseStatus::kPnpFailed) {
    return j;
  }
  const std::string F = e.frame;
  j["rms_pnp_px"] = e.rms_pnp_px;
  j["rms_refined_px"] = e.rms_refined_px;
  j["ambiguity_ratio"] = e.ambiguity_ratio;
  j["iterations"] = e.iterations;
  j["robust_loss"] = e.robust;
  j["p_Copt_" + F + "_m"] = Vector(e.p_Copt_F);
  j["q_Copt_" + F] = Quaternion(e.q_Copt_F);
  j["p_D_" + F + "_m"] = Vector(e.p_D_F);
  j["q_D_" + F] = Quaternion(e.q_D_F);
  j["R_D_" + F] = Matrix(e.q_D_F.toRotationMatrix());
  j["covariance_D"] = {{"order", "p_D (m), rotation vector in D (rad)"},
                       {"matrix", Matrix(e.covariance_D)}};
  j["timing_us"] = {{"pnp", e.timing.pnp_us},
                    {"refine", e.timing.refine_us},
                    {"covariance", e.timing.covariance_us}};
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Detects ArUco markers in an image and estimates each layout's pose (JSON)."};
  std::string image_path, camera_path, annotated_path;
  std::vector<std::string> layout_paths;
  std::string refinement = "edge-fit";
  bool aruco3 = false;
  double max_rms_px = 2.0;
  app.add_option("--image", image_path, "image file (any format OpenCV reads)")->required();
  app.add_option("--camera", camera_path,
                 "camera calibration YAML (ROS camera_info or OpenCV FileStorage)")
      ->required();
  app.add_option("--layout", layout_paths, "marker layout YAML (repeat for several)")->required();
  app.add_option("--save-annotated", annotated_path, "write the image with detections and axes");
  const std::map<std::string, cbfnav::estimation::CornerRefinement> refinements{
      {"none", cbfnav::estimation::CornerRefinement::kNone},
      {"subpix", cbfnav::estimation::CornerRefinement::kSubpix},
      {"contour", cbfnav::estimation::CornerRefinement::kContour},
      {"apriltag", cbfnav::estimation::CornerRefinement::kAprilTag},
      {"adaptive-subpix", cbfnav::estimation::CornerRefinement::kAdaptiveSubpix},
      {"edge-fit", cbfnav::estimation::CornerRefinement::kEdgeFit}};
  app.add_option("--corner-refinement", refinement, "corner refinement")
      ->check(
          CLI::IsMember({"none", "subpix", "contour", "apriltag", "adaptive-subpix", "edge-fit"}));
  app.add_flag("--aruco3", aruco3, "use OpenCV's faster ArUco3 detection");
  app.add_option("--max-rms-px", max_rms_px, "largest refined RMS that still counts as a pose")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  try {
    const cv::Mat image = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
    if (image.empty()) {
      std::cerr << "cbfnav-estimate: " << image_path << ": cannot read the image\n";
      return 2;
    }
    const auto camera =
        cbfnav::estimation::LoadCameraYaml(camera_path, std::array<int, 2>{image.cols, image.rows});
    std::vector<cbfnav::estimation::MarkerLayout> layouts;
    for (const std::string& path : layout_paths) {
      layouts.push_back(cbfnav::estimation::LoadLayoutYaml(path));
    }
    cbfnav::estimation::LocalizerOptions options;
    options.detector.corner_refinement = refinements.at(refinement);
    options.detector.use_aruco3 = aruco3;
    options.pose.max_rms_px = max_rms_px;
    const cbfnav::estimation::MarkerLocalizer localizer(camera, layouts, options);
    const cbfnav::estimation::LocalizationFrame frame = localizer.Localize(image);

    json out{{"image", image_path},
             {"image_size_px", {image.cols, image.rows}},
             {"detect_us", frame.detect_us},
             {"markers", json::array()},
             {"layouts", json::array()}};
    if (!frame.image_error.empty()) out["image_error"] = frame.image_error;
    for (const auto& d : frame.detections) {
      out["markers"].push_back(
          {{"dictionary", d.dictionary}, {"id", d.id}, {"corners_px", Corners(d)}});
    }
    bool all_valid = true;
    for (const LayoutPoseEstimate& e : frame.layouts) {
      out["layouts"].push_back(LayoutJson(e));
      all_valid = all_valid && e.valid();
    }
    std::cout << out.dump(2) << "\n";

    if (!annotated_path.empty()) {
      double axis_m = 0.1;
      if (!layouts.empty()) axis_m = layouts.front().marker_size_m;
      const cv::Mat annotated = cbfnav::estimation::Annotate(image, frame, camera, axis_m);
      if (!cv::imwrite(annotated_path, annotated)) {
        std::cerr << "cbfnav-estimate: cannot write " << annotated_path << "\n";
        return 2;
      }
    }
    return all_valid ? 0 : 1;
  } catch (const cbfnav::estimation::ConfigError& e) {
    std::cerr << "cbfnav-estimate: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cbfnav-estimate: " << e.what() << "\n";
    return 2;
  }
}
