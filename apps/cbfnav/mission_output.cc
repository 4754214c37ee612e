#include "mission_output.h"

#include "data_dir.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <fstream>
#include <optional>
#include <stdexcept>

namespace cbfnav::app {
namespace {

void Put(std::ostream& out, double v) {
  if (std::isfinite(v)) out << v;
  else out << "nan";
}

void Put(std::ostream& out, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) {
    if (i > 0) out << ',';
    Put(out, v[i]);
  }
}

void Put(std::ostream& out, const std::optional<Eigen::Vector3d>& v) {
  Put(out, v.value_or(Eigen::Vector3d::Constant(NAN)));
}

void Put(std::ostream& out, const std::optional<double>& v) { Put(out, v.value_or(NAN)); }

nlohmann::json Vector(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

bool MakeFigures(const std::string& out_dir, bool quiet, const std::string& who) {
  const std::string script = (DataDir() / "scripts" / "plot_mission.py").string();
  // Debian's interpreter, which has Debian's python3-matplotlib, even when another python3 comes
  // first on the PATH.
  const std::string python =
      std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = python + " " + ShellQuote(script) + " " + ShellQuote(out_dir);
  const int status = std::system(command.c_str());
  if (status != 0) {
    std::cerr << who << ": warning: the figure script failed (" << command << ")\n";
    return false;
  }
  if (!quiet) std::cout << "figures: " << out_dir << "/figures/*.png\n";
  return true;
}

void WriteSummary(const nlohmann::json& summary, const std::string& path) {
  std::ofstream out(path);
  out << summary.dump(2) << "\n";
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write");
}

void WriteTrajectoryCsv(const sim::MissionResult& result, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out.precision(9);
  out << "t_s,phase,"
         "x_W_true_m,y_W_true_m,z_W_true_m,x_T_true_m,y_T_true_m,z_T_true_m,"
         "x_D_W_true_m,y_D_W_true_m,z_D_W_true_m,"
         "x_W_est_m,y_W_est_m,z_W_est_m,x_T_est_m,y_T_est_m,z_T_est_m,"
         "vx_W_true_mps,vy_W_true_mps,vz_W_true_mps,"
         "ux_nom_mps,uy_nom_mps,uz_nom_mps,ux_mps,uy_mps,uz_mps,"
         "vx_des_mps,vy_des_mps,vz_des_mps,ex_mps,ey_mps,ez_mps,"
         "h_v,h_d,h_v_true,h_d_true,K1,K2,K3,kappa_hat_N,m_hat_kg,"
         "filtered,filter_status,qp_status,solve_time_s,pose_loss,wind_speed_mps,"
         "u0_px,v0_px,u1_px,v1_px,u2_px,v2_px,u3_px,v3_px\n";
  for (const sim::TrajectoryRow& r : result.rows) {
    Put(out, r.t_s);
    out << ',' << core::ToString(r.phase) << ',';
    Put(out, r.p_W_D_true);
    out << ',';
    Put(out, r.p_T_D_true);
    out << ',';
    Put(out, r.p_D_W_true);
    out << ',';
    Put(out, r.p_W_D_est);
    out << ',';
    Put(out, r.p_T_D_est);
    out << ',';
    Put(out, r.v_W_true);
    out << ',';
    Put(out, r.u_nom);
    out << ',';
    Put(out, r.u);
    out << ',';
    Put(out, r.v_des_i);
    out << ',';
    Put(out, r.e_i);
    out << ',';
    Put(out, r.h_v);
    out << ',';
    Put(out, r.h_d);
    out << ',' << r.h_v_true << ',' << r.h_d_true << ',' << r.dcbf.K1 << ',' << r.dcbf.K2 << ','
        << r.dcbf.K3 << ',' << r.kappa_hat_N << ',' << r.m_hat_kg << ',' << (r.pose_trusted ? 1 : 0)
        << ',' << core::ToString(r.filter_status) << ',' << solvers::ToString(r.qp_status) << ','
        << r.solve_time_s << ',' << core::ToString(r.pose_loss) << ',' << r.wind_speed_mps;
    for (const Eigen::Vector2d& uv : r.protected_corners_px) {
      out << ',';
      Put(out, uv.x());
      out << ',';
      Put(out, uv.y());
    }
    out << '\n';
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

nlohmann::json SummaryJson(const sim::MissionScenario& scenario, const sim::MissionResult& r) {
  nlohmann::json switches = nlohmann::json::array();
  for (const core::PhaseSwitch& s : r.switches) {
    switches.push_back({{"t_s", s.t_s},
                        {"from", core::ToString(s.from)},
                        {"to", core::ToString(s.to)},
                        {"site", core::ToString(s.site)},
                        {"K1", s.dcbf.K1},
                        {"K2", s.dcbf.K2},
                        {"K3", s.dcbf.K3},
                        {"p_site_D_m", Vector(s.p_site_D)}});
  }
  nlohmann::json touchdown = nullptr;
  if (r.touchdown) {
    touchdown = {{"t_s", r.touchdown->t_s},
                 {"surface", sim::ToString(r.touchdown->surface)},
                 {"p_T_D_m", Vector(r.touchdown->p_T_D)},
                 {"p_W_D_m", Vector(r.touchdown->p_W_D)}};
  }
  nlohmann::json filter_events = nlohmann::json::array();
  for (const sim::FilterEvent& e : r.filter_events) {
    filter_events.push_back({{"t_s", e.t_s},
                             {"phase", core::ToString(e.phase)},
                             {"filter_status", core::ToString(e.status)},
                             {"solver_status", solvers::ToString(e.qp_status)},
                             {"message", e.message}});
  }
  const sim::FaultCounts& f = r.faults_injected;
  const nlohmann::json faults = {{"frames_dropped", f.frames_dropped},
                                 {"outliers", f.outliers},
                                 {"late_frames", f.late_frames},
                                 {"nan_poses", f.nan_poses},
                                 {"nan_imu_samples", f.nan_imu_samples},
                                 {"backend_failures", f.backend_failures},
                                 {"backend_timeouts", f.backend_timeouts},
                                 {"fallback_failures", f.fallback_failures}};
  return {
      {"scenario", scenario.name},
      {"backend", scenario.filter == "cbf_qp" ? scenario.filter_options.backend : "none"},
      {"filter", scenario.filter},
      {"sensing", sim::ToString(scenario.sensing)},
      {"seed", scenario.seed},
      {"outcome", r.outcome},
      {"landed", r.landed},
      {"landing_error_m", r.touchdown ? nlohmann::json(r.landing_error_m) : nullptr},
      {"touchdown_speed_mps", r.touchdown ? nlohmann::json(r.touchdown_speed_mps) : nullptr},
      {"touchdown", touchdown},
      {"navigator_error_at_touchdown",
       {{"position_m", std::isnan(r.touchdown_nav_position_error_m)
                           ? nlohmann::json(nullptr)
                           : nlohmann::json(r.touchdown_nav_position_error_m)},
        {"velocity_mps", std::isnan(r.touchdown_nav_velocity_error_mps)
                             ? nlohmann::json(nullptr)
                             : nlohmann::json(r.touchdown_nav_velocity_error_mps)}}},
      {"mission_time_s", r.mission_time_s},
      {"barriers",
       {{"ascending", scenario.autopilot.mission.ascending_barrier},
        {"descending", scenario.autopilot.mission.descending_barrier}}},
      {"vcbf",
       {{"theta_f_deg", scenario.autopilot.mission.vcbf.theta_f_rad * 180.0 / std::numbers::pi},
        {"p_D_C_m", Vector(scenario.autopilot.mission.vcbf.p_D_C)}}},
      {"switches", switches},
      {"switches_dropped", r.switches_dropped},
      {"min_h_v", r.min_h_v},
      {"min_h_d", r.min_h_d},
      {"phase_time_s", r.phase_time_s},
      {"pose_lost_s", r.pose_lost_s},
      {"solver_time_s",
       {{"median", r.solve_time.median_s},
        {"p99", r.solve_time.p99_s},
        {"max", r.solve_time.max_s},
        {"count", r.solve_time.count}}},
      {"filter_status_counts", r.filter_status_counts},
      {"solver_status_counts", r.qp_status_counts},
      {"position_loop_overruns", r.position_overruns},
      {"poses_rejected", r.poses_rejected},
      {"poses_invalid", r.poses_invalid},
      {"poses_out_of_order", r.poses_out_of_order},
      {"imu_samples_rejected", r.imu_samples_rejected},
      {"rotor_command_replacements", r.rotor_command_replacements},
      {"faults_injected", faults},
      {"fallback_backend", scenario.filter_options.fallback_backend},
      {"fallback_events", r.fallback_events},
      {"backend_hold_events", r.backend_hold_events},
      {"filter_events", filter_events},
      {"camera",
       {{"width_px", scenario.camera.camera.intrinsics().width_px},
        {"height_px", scenario.camera.camera.intrinsics().height_px},
        {"frames", r.camera_frames},
        {"full_frames", r.camera_full_frames},
        {"whole_renders", r.camera_whole_renders},
        {"render_time_s", r.render_time_s},
        {"estimate_time_s", r.estimate_time_s}}},
      {"wall_time_s", r.wall_time_s},
      {"real_time_factor", r.real_time_factor},
  };
}

}  // namespace cbfnav::app
