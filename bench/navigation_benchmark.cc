// The navigator's cost (issue 12): one IMU propagation at 1 kHz (target <= 2 us) and one marker
// pose update (target <= 20 us), with the parts they are made of, and the simulated IMU model
// that feeds it in every simulated mission. Report the medians
// (--benchmark_repetitions=5 --benchmark_report_aggregates_only=true).
#include <array>
#include <cmath>

#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>

#include "cbfnav/core/navigation/relative_navigator.h"
#include "cbfnav/sim/plant/quadrotor_plant.h"
#include "cbfnav/sim/plant/world.h"
#include "cbfnav/sim/sensors/imu_sensor.h"

namespace {

using namespace cbfnav;

constexpr double kImuDt_s = 0.001;

// A second of a drone swaying about a hover at 1 kHz: the attitude and specific force vary as in
// flight, so that no product is of an identity.
const std::array<core::ImuSample, 1000>& SwayingSamples() {
  static const std::array<core::ImuSample, 1000> samples = [] {
    std::array<core::ImuSample, 1000> out;
    for (std::size_t k = 0; k < out.size(); ++k) {
      const double t = kImuDt_s * static_cast<double>(k);
      const double roll = 0.05 * std::sin(2.0 * t), pitch = 0.04 * std::cos(3.0 * t);
      out[k].stamp_s = t;
      out[k].q_N_D = Eigen::AngleAxisd(0.3 + 0.1 * t, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
      out[k].specific_force_D = {0.2 * std::sin(5.0 * t), -0.1 * std::cos(4.0 * t),
                                 -core::kGravity_mps2 + 0.3 * std::sin(7.0 * t)};
      out[k].omega_D = {0.1 * std::cos(2.0 * t), -0.12 * std::sin(3.0 * t), 0.1};
    }
    return out;
  }();
  return samples;
}

// Both frames as the ideal pose sensor gives them: 3 mm and 0.3 deg of noise in D.
core::RelativePoseMeasurement BothFramesSeen(double stamp_s) {
  core::RelativePoseMeasurement m;
  m.stamp_s = stamp_s;
  for (core::FramePose* f : {&m.base, &m.target}) {
    f->valid = true;
    f->covariance.diagonal() << 9e-6, 9e-6, 9e-6, 2.7e-5, 2.7e-5, 2.7e-5;
  }
  m.base.p_D_F = {0.1, -0.05, 1.5};
  m.target.p_D_F = {1.0, 0.2, 1.4};
  m.target.q_D_F = Eigen::Quaterniond(Eigen::AngleAxisd(-1.2, Eigen::Vector3d::UnitZ()));
  return m;
}

// A navigator that has flown `seconds` of samples and seen both frames.
core::RelativeNavigator FlownNavigator(double seconds) {
  core::RelativeNavigator nav;
  const auto& samples = SwayingSamples();
  const long n = std::lround(seconds / kImuDt_s);
  for (long k = 0; k < n; ++k) {
    core::ImuSample s = samples[static_cast<std::size_t>(k) % samples.size()];
    s.stamp_s = kImuDt_s * static_cast<double>(k);
    nav.AddImu(s);
    if (k == n / 2) nav.AddPose(BothFramesSeen(s.stamp_s));
  }
  return nav;
}

// RelativeNavigator::AddImu: the filter's prediction and the dead-reckoned history.
void BM_ImuPropagation(benchmark::State& state) {
  core::RelativeNavigator nav = FlownNavigator(1.0);
  const auto& samples = SwayingSamples();
  double t = 1.0;
  std::size_t k = 0;
  for (auto _ : state) {
    core::ImuSample s = samples[k++ % samples.size()];
    s.stamp_s = t += kImuDt_s;
    benchmark::DoNotOptimize(nav.AddImu(s));
  }
  if (!nav.filter().covariance().allFinite()) state.SkipWithError("covariance not finite");
}
BENCHMARK(BM_ImuPropagation);

// InertialFilter::Predict alone: the 16-state mean at every step, and the covariance at every
// step (Arg 0: covariance_period_s = 0) or every 10 ms (Arg 1, the default).
void BM_FilterPredict(benchmark::State& state) {
  core::InertialFilterParams params;
  if (state.range(0) == 0) params.covariance_period_s = 0.0;
  core::InertialFilter filter(params);
  filter.StartFrame(0, {0.1, 0.0, -1.5}, 0.3, Eigen::Matrix3d::Identity() * 1e-4, 1e-4);
  filter.StartFrame(1, {-1.0, 0.2, -1.4}, -1.2, Eigen::Matrix3d::Identity() * 1e-4, 1e-4);
  const auto& samples = SwayingSamples();
  std::size_t k = 0;
  for (auto _ : state) {
    const core::ImuSample& s = samples[k++ % samples.size()];
    filter.Predict(s.specific_force_D, s.q_N_D.toRotationMatrix(), kImuDt_s);
    benchmark::DoNotOptimize(filter.state().data());
  }
  if (!filter.covariance().allFinite()) state.SkipWithError("covariance not finite");
  state.SetLabel(state.range(0) == 0 ? "covariance every step" : "covariance every 10 ms");
}
BENCHMARK(BM_FilterPredict)->Arg(0)->Arg(1);

// RelativeNavigator::AddPose of one frame (Arg 0: the base) or both (Arg 1), 50 ms late: the
// history lookup, the measurement in N, the gate and the Kalman update of each frame.
void BM_MarkerUpdate(benchmark::State& state) {
  const bool both = state.range(0) != 0;
  core::RelativeNavigator nav = FlownNavigator(1.0);
  double stamp = 1.0 - 0.05;
  int rejected = 0;
  for (auto _ : state) {
    core::RelativePoseMeasurement m = BothFramesSeen(stamp += 1e-7);
    if (!both) m.target.valid = false;
    rejected += nav.AddPose(m) ? 0 : 1;
  }
  if (rejected > 0) state.SkipWithError("a pose was rejected: the update was not timed");
  state.SetLabel(both ? "both frames" : "one frame");
}
BENCHMARK(BM_MarkerUpdate)->Arg(0)->Arg(1);

// RelativeNavigator::Frame: what the mission reads each position step (the pose now and its
// position_sigma_m, an eigenvalue problem).
void BM_FrameQuery(benchmark::State& state) {
  const core::RelativeNavigator nav = FlownNavigator(1.0);
  for (auto _ : state) {
    auto pose = nav.Frame(core::RobotFrame::kBase);
    benchmark::DoNotOptimize(pose);
  }
}
BENCHMARK(BM_FrameQuery);

// The largest eigenvalue of a 3 x 3 position covariance, as Frame() needs for position_sigma_m:
// Eigen's iterative solver (Arg 0, what Frame() used before) against its closed form (Arg 1,
// what it uses).
void BM_PositionSigma(benchmark::State& state) {
  const bool direct = state.range(0) != 0;
  const core::RelativeNavigator nav = FlownNavigator(1.0);
  const Eigen::Matrix3d P_y = nav.filter().position_covariance(0);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  double largest = 0.0;
  for (auto _ : state) {
    if (direct) {
      eigen.computeDirect(P_y, Eigen::EigenvaluesOnly);
    } else {
      eigen.compute(P_y, Eigen::EigenvaluesOnly);
    }
    largest = eigen.eigenvalues().maxCoeff();
    benchmark::DoNotOptimize(largest);
  }
  if (!(largest > 0.0)) state.SkipWithError("no positive eigenvalue");
  state.SetLabel(direct ? "closed form" : "iterative");
}
BENCHMARK(BM_PositionSigma)->Arg(0)->Arg(1);

// sim::ImuSensor::Poll: the simulated BMI088 and the flight controller's attitude filter, once
// per 1 kHz step of every simulated mission.
void BM_SimulatedImu(benchmark::State& state) {
  const sim::World world;
  sim::QuadrotorPlant plant(sim::QuadrotorParams{}, world);
  sim::PlantState hover;
  hover.p_W_D = {0.0, 0.0, -1.5};
  plant.Reset(hover);
  sim::ImuSensor imu;
  double t = 0.0;
  int samples = 0;
  for (auto _ : state) {
    const auto s = imu.Poll(t, plant);
    samples += s.has_value() ? 1 : 0;
    benchmark::DoNotOptimize(s);
    t += kImuDt_s;
  }
  if (samples != static_cast<int>(state.iterations())) state.SkipWithError("a sample was skipped");
}
BENCHMARK(BM_SimulatedImu);

}  // namespace

BENCHMARK_MAIN();
