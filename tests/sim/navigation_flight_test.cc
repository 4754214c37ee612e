// The navigator on simulated flights (issue 12, docs/navigation.md): its estimate against the
// truth on the paper's settings flown as the mission flies them, with ideal sensing and the MEMS
// IMU (NEES consistency), and its drift once the markers stop, against what the IMU model
// predicts.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "cbfnav/core/autopilot/autopilot.h"
#include "cbfnav/core/filters/safety_filter_registry.h"
#include "cbfnav/sim/mission/mission_config.h"
#include "cbfnav/sim/plant/denormals.h"
#include "cbfnav/sim/plant/quadrotor_plant.h"
#include "cbfnav/sim/sensors/ideal_pose_sensor.h"
#include "cbfnav/sim/sensors/imu_sensor.h"
#include "cbfnav/sim/wind/dryden_wind.h"

namespace cbfnav::sim {
namespace {

using core::MissionPhase;
using core::RobotFrame;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

MissionScenario IdealSetting(const std::string& name, std::uint64_t seed) {
  MissionScenario s = LoadMissionScenario(std::string(CBFNAV_SOURCE_DIR) + "/configs/" + name +
                                          ".yaml");
  s.sensing = Sensing::kIdeal;
  s.seed = seed;
  return s;
}

// One position step of a flight: the truth and the onboard software.
struct FlightStep {
  double t_s;
  const PlantState& truth;
  const World& world;
  const core::Autopilot& autopilot;
  const ImuSensor& imu;
  const core::ImuSample& imu_sample;  // the newest
};

// The random sources' indices of MissionSimulation::Run (mission_simulation.cc, SeedIndex).
constexpr std::uint64_t kWindSeed = 1, kImuSeed = 2, kPoseSensorSeed = 3;

// Flies `s` (ideal sensing, no faults) with the components, seeds and call order of
// MissionSimulation::Run until touchdown, and shows `each` every position step, the autopilot
// with it (the mission's rows carry the estimate but not its covariance). TheReplayIsTheMission
// checks that it flies the mission's own trajectory.
void FlyAsTheMission(const MissionScenario& s, const std::function<void(const FlightStep&)>& each) {
  const ScopedFlushDenormals flush_denormals;
  const World world(s.sim.world);
  QuadrotorPlant plant(s.sim.plant, world);
  WindParams wind_params = s.sim.wind;
  wind_params.seed = DeriveSeed(s.seed, kWindSeed);
  DrydenWind wind(wind_params, plant.dt_s());
  ImuParams imu_params = s.sim.imu;
  imu_params.seed = DeriveSeed(s.seed, kImuSeed);
  ImuSensor imu(imu_params);
  IdealPoseSensorParams pose_params = s.sim.pose_sensor;
  pose_params.seed = DeriveSeed(s.seed, kPoseSensorSeed);
  IdealPoseSensor pose_sensor(pose_params, world);
  core::Autopilot autopilot(s.autopilot, core::MakeSafetyFilter(s.filter, s.filter_options));
  plant.Reset(plant.RestingState(s.start_xy_W_m.x(), s.start_xy_W_m.y(), 0.0, s.start_yaw_rad));
  core::ImuSample newest;
  while (plant.time_s() < s.max_time_s) {
    const double t = plant.time_s();
    if (const auto sample = imu.Poll(t, plant)) {
      autopilot.OnImu(*sample);
      newest = *sample;
    }
    if (const auto m = pose_sensor.Poll(t, plant.state())) autopilot.OnPose(*m);
    const core::AutopilotOutput& out = autopilot.Step(t, plant.dt_s());
    if (out.position_step) each({t, plant.state(), world, autopilot, imu, newest});
    if (autopilot.mission_command().phase >= MissionPhase::kTouchdown) return;
    plant.Step(out.rotor_speed_radps, wind.Step());
  }
}

TEST(NavigationFlight, TheReplayIsTheMission) {
  const MissionScenario s = IdealSetting("setting1", 1);
  const MissionResult mission = MissionSimulation(s).Run();
  std::size_t k = 0;
  double worst_truth_m = 0.0, worst_estimate_m = 0.0;
  FlyAsTheMission(s, [&](const FlightStep& step) {
    ASSERT_LT(k, mission.rows.size());
    const TrajectoryRow& row = mission.rows[k++];
    EXPECT_EQ(row.t_s, step.t_s);
    worst_truth_m = std::max(worst_truth_m, (row.p_W_D_true - step.truth.p_W_D).norm());
    if (const auto base = step.autopilot.navigator().Frame(RobotFrame::kBase)) {
      ASSERT_TRUE(row.p_W_D_est.has_value());
      worst_estimate_m = std::max(worst_estimate_m, (*row.p_W_D_est - base->pose.p_F_D()).norm());
    }
  });
  EXPECT_GT(k, 1000u);  // more than 10 s flown
  EXPECT_EQ(worst_truth_m, 0.0);
  EXPECT_EQ(worst_estimate_m, 0.0);
}

// The navigator's error in the frame flown (W, then T) of [position; velocity], with the
// covariance it claims: its [y_F; v] covariance (the filter's, with the tilt's share of y_F,
// PositionCovarianceN) rotated from N into F, plus what the uncertainty of F's heading in N makes
// of each vector. That heading error dpsi (R_F^N true = Exp(dpsi z) R_F^N) turns x_F into
// x_F - dpsi z x x_F: J = [[p_F]x z; [v_F]x z]. The heading is uncorrelated with the filter's
// other states (no process or measurement term couples them).
struct NavigationError {
  Vector6d e;
  Matrix6d P;
  double position_sigma_m = 0.0;  // what the mission reads
};

Eigen::Matrix3d Skew(const Eigen::Vector3d& x) {
  Eigen::Matrix3d S;
  S << 0.0, -x.z(), x.y(), x.z(), 0.0, -x.x(), -x.y(), x.x(), 0.0;
  return S;
}

std::optional<NavigationError> ErrorInFlownFrame(const FlightStep& step) {
  const core::RelativeNavigator& nav = step.autopilot.navigator();
  const RobotFrame frame = step.autopilot.output().frame;
  const auto pose = nav.Frame(frame);
  if (!pose) return std::nullopt;
  const bool base = frame == RobotFrame::kBase;
  const Eigen::Matrix3d R_W_F = base ? Eigen::Matrix3d::Identity() : step.world.R_W_T();
  const Eigen::Vector3d p_W_F = base ? Eigen::Vector3d::Zero() : step.world.p_W_T();
  const Eigen::Vector3d p_F = pose->pose.p_F_D(), v_F = nav.StateIn(frame).v_i;
  NavigationError out;
  out.e << p_F - R_W_F.transpose() * (step.truth.p_W_D - p_W_F),
      v_F - R_W_F.transpose() * step.truth.v_W;

  const core::InertialFilter& filter = nav.filter();
  const int f = base ? 0 : 1;
  const int y = 6 + 4 * f, v = 0;  // x = [v, b, y_W, psi_W, y_T, psi_T] (inertial_filter.h)
  const core::InertialFilter::Covariance& P = filter.covariance();
  Matrix6d P_N;
  P_N << nav.PositionCovarianceN(frame), P.block<3, 3>(y, v), P.block<3, 3>(v, y),
      P.block<3, 3>(v, v);
  Matrix6d R = Matrix6d::Zero();
  R.topLeftCorner<3, 3>() = R.bottomRightCorner<3, 3>() = core::YawRotation(filter.heading_rad(f));
  Vector6d J;
  J << Skew(p_F).col(2), Skew(v_F).col(2);
  out.P = R * P_N * R.transpose() + filter.heading_variance(f) * J * J.transpose();
  out.position_sigma_m = pose->position_sigma_m;
  return out;
}

// The autocorrelation of the whitened errors at `lag` samples, pooled over flights and axes.
double Autocorrelation(const std::vector<std::vector<Vector6d>>& flights, std::size_t lag) {
  double sum = 0.0, sum0 = 0.0;
  for (const auto& w : flights) {
    for (std::size_t k = 0; k + lag < w.size(); ++k) sum += w[k].dot(w[k + lag]);
    for (const Vector6d& x : w) sum0 += x.squaredNorm();
  }
  return sum / sum0;
}

// Position steps between NEES samples: 2 s.
constexpr int kDecimation = 200;

// A time average over flights, with its standard error by batch means: the samples of one flight
// are not independent (the whitened errors correlate for tens of seconds: the flight
// controller's tilt error), the flights are. So each flight is one batch, and the spread of the
// flights' sums about the mean gives the variance of the mean (the ratio estimator's).
class FlightAverage {
 public:
  void Add(double x) { flight_sum_ += x, ++flight_n_; }
  void EndFlight() {
    if (flight_n_ > 0) sums_.push_back(flight_sum_), counts_.push_back(flight_n_);
    flight_sum_ = 0.0, flight_n_ = 0;
  }
  double mean() const {
    double s = 0.0, n = 0.0;
    for (std::size_t i = 0; i < sums_.size(); ++i) s += sums_[i], n += counts_[i];
    return n > 0.0 ? s / n : 0.0;
  }
  double standard_error() const {
    const double m = mean();
    const double k = static_cast<double>(sums_.size());
    double spread = 0.0, n = 0.0;
    for (std::size_t i = 0; i < sums_.size(); ++i) {
      spread += std::pow(sums_[i] - m * counts_[i], 2);
      n += counts_[i];
    }
    return k > 1.0 ? std::sqrt(k / (k - 1.0) * spread) / n : INFINITY;
  }
  int flights() const { return static_cast<int>(sums_.size()); }
  int samples() const {
    int n = 0;
    for (int c : counts_) n += c;
    return n;
  }

 private:
  std::vector<double> sums_;
  std::vector<int> counts_;
  double flight_sum_ = 0.0;
  int flight_n_ = 0;
};

struct NeesStats {
  FlightAverage nees, nees_position, nees_velocity;
  FlightAverage sigma_ratio;  // |e_p|^2 / (3 position_sigma_m^2)
  std::vector<std::vector<Vector6d>> whitened;  // every position step, per flight
};

// The navigator's NEES on both settings, ideal sensing, seeds [first, last], sampled every
// kDecimation position steps from the first pose of the frame flown to touchdown.
NeesStats FlightNees(std::uint64_t first_seed, std::uint64_t last_seed,
                     const std::function<void(MissionScenario*)>& modify = {}) {
  NeesStats out;
  for (const std::string setting : {"setting1", "setting2"}) {
    for (std::uint64_t seed = first_seed; seed <= last_seed; ++seed) {
      MissionScenario scenario = IdealSetting(setting, seed);
      if (modify) modify(&scenario);
      std::vector<Vector6d> w;
      long step = 0;
      FlyAsTheMission(scenario, [&](const FlightStep& s) {
        const auto error = ErrorInFlownFrame(s);
        if (!error) return;
        const Eigen::LLT<Matrix6d> llt(error->P);
        if (llt.info() != Eigen::Success) {
          ADD_FAILURE() << "covariance not positive definite at t = " << s.t_s;
          return;
        }
        w.push_back(llt.matrixL().solve(error->e));
        if (step++ % kDecimation != 0) return;
        const Vector6d& e = error->e;
        out.nees.Add(w.back().squaredNorm());
        out.nees_position.Add(
            e.head<3>().dot(error->P.topLeftCorner<3, 3>().ldlt().solve(e.head<3>())));
        out.nees_velocity.Add(
            e.tail<3>().dot(error->P.bottomRightCorner<3, 3>().ldlt().solve(e.tail<3>())));
        out.sigma_ratio.Add(e.head<3>().squaredNorm() / (3.0 * std::pow(error->position_sigma_m, 2)));
      });
      for (FlightAverage* a : {&out.nees, &out.nees_position, &out.nees_velocity, &out.sigma_ratio}) {
        a->EndFlight();
      }
      out.whitened.push_back(std::move(w));
    }
  }
  std::printf("NEES over %d flights, %d samples: %.3f +- %.3f (6 dof); position %.3f +- %.3f "
              "(3 dof), velocity %.3f +- %.3f (3 dof); |e_p|^2 / (3 position_sigma_m^2) %.3f; "
              "whitened autocorrelation at 0.1 s %.2f, 1 s %.2f, 2 s %.2f, 5 s %.2f, 10 s %.2f\n",
              out.nees.flights(), out.nees.samples(), out.nees.mean(), out.nees.standard_error(),
              out.nees_position.mean(), out.nees_position.standard_error(),
              out.nees_velocity.mean(), out.nees_velocity.standard_error(),
              out.sigma_ratio.mean(), Autocorrelation(out.whitened, 10),
              Autocorrelation(out.whitened, 100), Autocorrelation(out.whitened, 200),
              Autocorrelation(out.whitened, 500), Autocorrelation(out.whitened, 1000));
  return out;
}

// Consistent: the average's 95 % interval, by its batch-means standard error, holds the degrees
// of freedom, and is narrow enough to tell (half-width at most `resolution`).
void ExpectConsistent(const FlightAverage& a, double dof, double resolution, const char* what) {
  const double half = 1.96 * a.standard_error();
  EXPECT_LT(half, resolution) << what << ": too few flights to tell";
  EXPECT_GT(a.mean() + half, dof) << what << ": conservative";
  EXPECT_LT(a.mean() - half, dof) << what << ": overconfident";
}

// The seeds of the consistency test: none was used to choose the filter's noise (seeds 1-8).
constexpr std::uint64_t kFirstSeed = 11, kLastSeed = 34;

TEST(NavigationFlight, NeesIsConsistentOnThePaperSettings) {
  // GIVEN the paper's two settings, ideal sensing (30 Hz, 50 ms latency) and the MEMS IMU, on
  // 24 seeds each (48 flights) that the filter was not tuned on, flown until touchdown
  const NeesStats stats = FlightNees(kFirstSeed, kLastSeed);
  ASSERT_EQ(stats.nees.flights(), 48);
  // THEN the average NEES of [position; velocity] (6 degrees of freedom) is 6 within its 95 %
  // interval, and so are the position's and the velocity's (3 each); the intervals are narrow
  // enough to reject the filter of 2026-12-24, without the turns' noise and with the tilt at
  // 0.01 rad (DISABLED_NeesDiagnosis: 7.62 +- 0.54, the position's 1.38, the velocity's 6.40)
  ExpectConsistent(stats.nees, 6.0, 1.2, "position and velocity");
  ExpectConsistent(stats.nees_position, 3.0, 0.8, "position");
  ExpectConsistent(stats.nees_velocity, 3.0, 0.8, "velocity");
  // and the position uncertainty the mission reads does not understate the error: the scalar
  // sigma bounds the error on its largest axis, so the ratio is at most 1 and more than that only
  // by the average's own uncertainty
  EXPECT_LT(stats.sigma_ratio.mean() - 1.96 * stats.sigma_ratio.standard_error(), 1.0);
}

// Without the IMU's errors (the flight controller's attitude then exact) the filter's own
// assumptions hold, and it must not be overconfident.
void WithoutImuErrors(MissionScenario* s) {
  s->sim.imu.accel = {};
  s->sim.imu.gyro = {};
  s->sim.imu.attitude.magnetometer_noise_rad = 0.0;
  s->sim.imu.attitude.heading_random_walk = 0.0;
}

TEST(NavigationFlight, WithAPerfectImuTheFilterIsNotOverconfident) {
  const NeesStats stats = FlightNees(11, 14, WithoutImuErrors);
  ASSERT_GT(stats.nees.samples(), 50);
  EXPECT_LT(stats.nees.mean() - 1.96 * stats.nees.standard_error(), 6.0);
}

// A tool, not a check: prints the NEES with the IMU's errors removed in turn, and with the
// filter's allowances for them removed: the tables in docs/navigation.md ("Measured"). Run with
// --gtest_also_run_disabled_tests.
TEST(NavigationFlight, DISABLED_NeesDiagnosis) {
  const auto run = [](const char* what, const std::function<void(MissionScenario*)>& modify) {
    std::printf("%s:\n", what);
    FlightNees(kFirstSeed, kLastSeed, modify);
  };
  run("as configured", {});
  run("the filter without the turns' bias noise", [](MissionScenario* s) {
    s->autopilot.navigation.filter.accel_bias_turn_walk = 0.0;
  });
  run("the filter's turn noise added at once (no spread over the levelling)",
      [](MissionScenario* s) { s->autopilot.navigation.filter.turn_spread_time_s = 0.0; });
  run("attitude_sigma 0.01 rad (before 2026-12-25)", [](MissionScenario* s) {
    s->autopilot.navigation.attitude_sigma_rad = 0.01;
  });
  run("the filter of 2026-12-24 (no turn noise, attitude_sigma 0.01 rad)", [](MissionScenario* s) {
    s->autopilot.navigation.filter.accel_bias_turn_walk = 0.0;
    s->autopilot.navigation.attitude_sigma_rad = 0.01;
  });
  run("gyroscope without misalignment", [](MissionScenario* s) {
    s->sim.imu.gyro.misalignment_sigma_rad = 0.0;
  });
  run("gyroscope without bias, scale error and misalignment (its noise kept)",
      [](MissionScenario* s) {
        s->sim.imu.gyro.turn_on_bias_sigma = s->sim.imu.gyro.bias_random_walk = 0.0;
        s->sim.imu.gyro.scale_error_sigma = s->sim.imu.gyro.misalignment_sigma_rad = 0.0;
      });
  run("perfect IMU (no errors at all)", WithoutImuErrors);
  run("no wind", [](MissionScenario* s) {
    s->sim.wind.mean_speed_mps = 0.0;
    s->sim.wind.turbulence = false;
  });
}

// A tool, not a check: the flight controller's tilt error (its attitude estimate against the
// truth, as a rotation vector, about N's level axes) on the flights of DISABLED_NeesDiagnosis:
// the table in docs/navigation.md ("Where it comes from"). Run with
// --gtest_also_run_disabled_tests.
TEST(NavigationFlight, DISABLED_TiltErrorOfTheFlightController) {
  for (const std::string setting : {"setting1", "setting2"}) {
    for (std::uint64_t seed = 11; seed <= 14; ++seed) {
      std::vector<Eigen::Vector2d> tilt;  // every position step, rad
      double yaw_turned_rad = 0.0;
      FlyAsTheMission(IdealSetting(setting, seed), [&](const FlightStep& s) {
        const Eigen::Matrix3d R_N_D_true = s.imu.R_N_W() * s.truth.q_W_D.toRotationMatrix();
        const Eigen::AngleAxisd error(s.imu_sample.q_N_D.toRotationMatrix() *
                                      R_N_D_true.transpose());
        tilt.push_back((error.angle() * error.axis()).head<2>());
        yaw_turned_rad += std::abs(s.truth.omega_D.z()) * 0.01;
      });
      const auto correlation = [&](std::size_t lag) {
        double sum = 0.0, sum0 = 0.0;
        for (std::size_t k = 0; k < tilt.size(); ++k) {
          sum0 += tilt[k].squaredNorm();
          if (k + lag < tilt.size()) sum += tilt[k].dot(tilt[k + lag]);
        }
        return sum / sum0;
      };
      double sum2 = 0.0, worst = 0.0;
      for (const Eigen::Vector2d& t : tilt) {
        sum2 += t.squaredNorm();
        worst = std::max(worst, t.norm());
      }
      std::printf("%s seed %d: %.1f s flown, tilt error RMS per axis %.1f mrad, largest %.1f mrad, "
                  "correlation at 5 s %.2f, at 10 s %.2f; yaw turned %.2f rad\n",
                  setting.c_str(), static_cast<int>(seed), 0.01 * tilt.size(),
                  1e3 * std::sqrt(sum2 / (2.0 * tilt.size())), 1e3 * worst, correlation(500),
                  correlation(1000), yaw_turned_rad);
    }
  }
}

// The variance of the double integral over [0, tau] of a stationary process of variance var and
// correlation exp(-|s - u| / tau_c): int int (tau - s) (tau - u) var exp(-|s - u| / tau_c) ds du.
double DoubleIntegralVariance(double var, double tau_c, double tau) {
  constexpr int kN = 400;
  const double h = tau / kN;
  double sum = 0.0;
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      const double s = (i + 0.5) * h, u = (j + 0.5) * h;
      sum += (tau - s) * (tau - u) * std::exp(-std::abs(s - u) / tau_c);
    }
  }
  return var * sum * h * h;
}

constexpr double kHorizons_s[] = {5.0, 10.0, 15.0, 20.0};

struct BlindFlight {
  std::vector<double> measured_m, predicted_m, bias_term_m, random_m, navigator_sigma_m;
  Eigen::Vector3d accel_error_mps2, tilt_error_mps2, bias_estimate_mps2;
};

// A drone hovering 1.5 m over the base in calm air, flown on the true state (so the flight does
// not depend on the estimate), its navigator fed the MEMS IMU and, for the first kFixes_s, the
// ideal pose sensor's fixes; then none. Its position error in W grows from the fixes' end as
//   d(tau) = dv0 tau + a0 tau^2 / 2 + random,
// dv0 the velocity error at the last fix, a0 the acceleration error the filter integrates then
// (the accelerometer's bias, scale and misalignment errors "b", the flight controller's tilt
// error "g theta", less the filter's bias estimate, averaged over the last second of fixes), and
// the random part's variance that of the IMU model's white noise (N_a^2 tau^3 / 3 per axis), its
// bias random walk (s_b^2 tau^5 / 20) and the tilt error's wander about its value then (the
// gyroscope's noise through the attitude filter's levelling: an Ornstein-Uhlenbeck tilt of
// variance N_g^2 tau_tilt / 2 and correlation time tau_tilt, times g, on both horizontal axes).
BlindFlight FlyBlind(std::uint64_t seed) {
  constexpr double kFixes_s = 20.0;
  const MissionScenario s = IdealSetting("setting1", seed);
  SimConfig config = s.sim;
  config.wind.mean_speed_mps = 0.0;
  config.wind.turbulence = false;
  const ScopedFlushDenormals flush_denormals;
  const World world(config.world);
  QuadrotorPlant plant(config.plant, world);
  DrydenWind wind(config.wind, plant.dt_s());
  ImuParams imu_params = config.imu;
  imu_params.seed = DeriveSeed(seed, kImuSeed);
  ImuSensor imu(imu_params);
  IdealPoseSensorParams pose_params = config.pose_sensor;
  pose_params.seed = DeriveSeed(seed, kPoseSensorSeed);
  IdealPoseSensor pose_sensor(pose_params, world);
  core::RelativeNavigator nav(s.autopilot.navigation);
  core::FlightController controller(s.autopilot.flight);
  const Eigen::Vector3d p_hover_W(0.0, 0.0, -1.5);
  PlantState start;
  start.p_W_D = p_hover_W;
  plant.Reset(start);

  core::FlightCommand command;
  double last_imu_s = 0.0;
  Eigen::Vector3d accel_sum = Eigen::Vector3d::Zero(), tilt_sum = Eigen::Vector3d::Zero();
  int accel_averaged = 0, tilt_averaged = 0;
  Eigen::Vector3d e0, dv0, a0_W;
  BlindFlight out;
  std::size_t next_horizon = 0;
  bool blind = false;
  while (next_horizon < std::size(kHorizons_s)) {
    const double t = plant.time_s();
    const PlantState& truth = plant.state();
    if (const auto sample = imu.Poll(t, plant)) {
      nav.AddImu(*sample);
      core::InertialState state{t, truth.v_W, truth.q_W_D, truth.omega_D};
      const Eigen::Vector3d v_des_W = (p_hover_W - truth.p_W_D).cwiseMax(-0.5).cwiseMin(0.5);
      command = controller.Step(state, {v_des_W, 0.0}, t - last_imu_s);
      last_imu_s = t;
      // In N: R_est f_meas - R_true f_true = R_est (f_meas - f_true) + (R_est - R_true) f_true.
      // The accelerometer's error less its bias (scale and misalignment, constant in a hover, and
      // white noise) is averaged over 10 s, to average the noise away; the tilt's over 1 s.
      const Eigen::Matrix3d R_est = sample->q_N_D.toRotationMatrix();
      if (t >= kFixes_s - 10.0 && !blind) {
        accel_sum += R_est * (sample->specific_force_D - plant.specific_force_D() -
                              imu.accel_bias_D());
        ++accel_averaged;
      }
      if (t >= kFixes_s - 1.0 && !blind) {
        const Eigen::Matrix3d R_true = imu.R_N_W() * truth.q_W_D.toRotationMatrix();
        tilt_sum += (R_est - R_true) * plant.specific_force_D();
        ++tilt_averaged;
      }
    }
    if (!blind) {
      if (const auto m = pose_sensor.Poll(t, truth)) nav.AddPose(*m);
    }
    const auto base = nav.Frame(RobotFrame::kBase);
    const Eigen::Vector3d e =
        base ? Eigen::Vector3d(base->pose.p_F_D() - truth.p_W_D) : Eigen::Vector3d::Zero();
    if (!blind && t >= kFixes_s) {
      blind = true;
      const Eigen::Matrix3d R_W_N = core::YawRotation(nav.filter().heading_rad(0));
      e0 = e;
      dv0 = nav.StateIn(RobotFrame::kBase).v_i - truth.v_W;
      const Eigen::Matrix3d R_W_D = nav.StateIn(RobotFrame::kBase).R_i_D();
      out.accel_error_mps2 = R_W_N * accel_sum / accel_averaged + R_W_D * imu.accel_bias_D();
      out.tilt_error_mps2 = R_W_N * tilt_sum / tilt_averaged;
      out.bias_estimate_mps2 = R_W_D * nav.filter().accel_bias_D();
      a0_W = out.accel_error_mps2 + out.tilt_error_mps2 - out.bias_estimate_mps2;
    }
    if (blind && t >= kFixes_s + kHorizons_s[next_horizon] - 1e-9) {
      const double tau = kHorizons_s[next_horizon++];
      const Eigen::Vector3d d = dv0 * tau + 0.5 * a0_W * tau * tau;
      const double n_a = imu_params.accel.noise_density, s_b = imu_params.accel.bias_random_walk;
      const double n_g = imu_params.gyro.noise_density;
      const double tau_tilt = imu_params.attitude.tilt_time_constant_s;
      const double var_tilt_accel = std::pow(core::kGravity_mps2 * n_g, 2) * tau_tilt / 2.0;
      const double random_var = 3.0 * n_a * n_a * std::pow(tau, 3) / 3.0 +
                                3.0 * s_b * s_b * std::pow(tau, 5) / 20.0 +
                                2.0 * DoubleIntegralVariance(var_tilt_accel, tau_tilt, tau);
      out.measured_m.push_back((e - e0).norm());
      out.bias_term_m.push_back(d.norm());
      out.random_m.push_back(std::sqrt(random_var));
      out.predicted_m.push_back(std::sqrt(d.squaredNorm() + random_var));
      out.navigator_sigma_m.push_back(
          std::sqrt(nav.filter().position_covariance(0).trace()));
    }
    plant.Step(command.rotors.speed_radps, wind.Step());
  }
  return out;
}

TEST(NavigationDrift, PositionErrorGrowsWithoutFixesAsTheImuModelPredicts) {
  // GIVEN eight runs (IMU seeds not used for tuning) of 20 s of fixes, then 20 s without
  constexpr int kRuns = 8;
  std::vector<double> measured2(std::size(kHorizons_s)), predicted2(std::size(kHorizons_s)),
      sigma2(std::size(kHorizons_s));
  for (int run = 0; run < kRuns; ++run) {
    const BlindFlight r = FlyBlind(21 + run);
    std::printf("seed %d: a0 = accel %.4f + tilt %.4f - bias estimate %.4f m/s^2 (norms);",
                21 + run, r.accel_error_mps2.norm(), r.tilt_error_mps2.norm(),
                r.bias_estimate_mps2.norm());
    for (std::size_t h = 0; h < std::size(kHorizons_s); ++h) {
      std::printf(" %gs: %.3f m (predicted %.3f: %.3f + random %.3f; navigator sigma %.3f)",
                  kHorizons_s[h], r.measured_m[h], r.predicted_m[h], r.bias_term_m[h],
                  r.random_m[h], r.navigator_sigma_m[h]);
      measured2[h] += r.measured_m[h] * r.measured_m[h] / kRuns;
      predicted2[h] += r.predicted_m[h] * r.predicted_m[h] / kRuns;
      sigma2[h] += r.navigator_sigma_m[h] * r.navigator_sigma_m[h] / kRuns;
    }
    std::printf("\n");
  }
  // THEN over the runs, the RMS drift after 10, 15 and 20 s blind is the IMU model's within a
  // factor of 2
  for (std::size_t h = 0; h < std::size(kHorizons_s); ++h) {
    const double ratio = std::sqrt(measured2[h] / predicted2[h]);
    std::printf("after %g s blind: RMS drift %.3f m, predicted %.3f m (ratio %.2f), navigator's "
                "RMS sigma %.3f m\n",
                kHorizons_s[h], std::sqrt(measured2[h]), std::sqrt(predicted2[h]), ratio,
                std::sqrt(sigma2[h]));
    if (kHorizons_s[h] < 10.0) continue;
    EXPECT_GT(ratio, 0.5) << kHorizons_s[h] << " s";
    EXPECT_LT(ratio, 2.0) << kHorizons_s[h] << " s";
  }
}

}  // namespace
}  // namespace cbfnav::sim
