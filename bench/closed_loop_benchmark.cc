// The cost of flying: one closed-loop step (plant RK4 + wind + sensors + the CBF filter + both
// inner loops + mixer) and a 60 s flight at 1 kHz with the ideal pose sensor; and the denormal
// regression of a plant at rest. Targets (issue 3): <= 0.5 us per step, <= 30 ms per 60 s flight.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include "cbfnav/core/barriers/visual_locking_cbf.h"
#include "cbfnav/core/control/flight_controller.h"
#include "cbfnav/core/filters/safety_filter_registry.h"
#include "cbfnav/sim/plant/denormals.h"
#include "cbfnav/sim/plant/quadrotor_plant.h"
#include "cbfnav/sim/sensors/ideal_pose_sensor.h"
#include "cbfnav/core/navigation/relative_navigator.h"
#include "cbfnav/sim/sensors/imu_sensor.h"
#include "cbfnav/sim/sim_config.h"
#include "cbfnav/sim/wind/dryden_wind.h"

namespace cbfnav {
namespace {

core::SafetyFilterOptions AnalyticBackend() {
  core::SafetyFilterOptions options;
  options.backend = "analytic";
  return options;
}

/// The paper's ascending phase, closed around the simulated X500: the ideal pose sensor's base
/// pose feeds the visual-locking CBF (alpha_v = 5, |u| <= 0.1 m/s), whose body-frame velocity
/// becomes v_des_W = R_W^D u* (eq. des_vel) for the tuned inner loops, in 5 m/s of wind with
/// turbulence. Starts resting on the base. With noisy_imu false the IMU reports the truth
/// (drawing its 9 Gaussians per sample is a sizeable share of a step).
class AscendingFlight {
 public:
  explicit AscendingFlight(bool noisy_imu)
      : config_(Config(noisy_imu)),
        world_(config_.world),
        plant_(config_.plant, world_),
        wind_(config_.wind, config_.plant.dt_s()),
        imu_(config_.imu),
        pose_sensor_(config_.pose_sensor, world_),
        controller_(core::FlightControllerParams::Tuned()),
        filter_(core::MakeSafetyFilter("cbf_qp", AnalyticBackend())) {
    request_.barrier = &barrier_;
    request_.alpha = 5.0;                 // alpha_v of the paper
    Reset();
  }

  void Reset() {
    plant_.Reset(plant_.RestingState(0.0, 0.0, 0.0));
    wind_.Reset();
    imu_.Reset();
    navigator_.Reset();
    pose_sensor_.Reset();
    controller_.Reset();
    has_sample_ = false;
    request_.p = plant_.RestingState(0.0, 0.0, 0.0).p_W_D * -1.0;  // base below until measured
    bad_filter_results_ = 0;
  }

  void Step() {
    const double t = plant_.time_s();
    const sim::PlantState& truth = plant_.state();
    if (const auto pose = pose_sensor_.Poll(t, truth); pose && pose->base.valid) {
      request_.p = pose->base.p_D_F;  // p_D^W, the argument of eq. (vcbf)
    }
    if (const std::optional<core::ImuSample> sample = imu_.Poll(t, plant_)) {
      navigator_.AddImu(*sample);
      const core::InertialState state = navigator_.StateIn(core::RobotFrame::kBase);
      // Lift off vertically first, as the mission's take-off does: tilting toward the target
      // with a foot still on the base makes the drone pivot on it in the wind.
      request_.u_nom = request_.p.z() < kLiftOffHeight_m ? kClimb : kTowardTarget;
      filter_->Filter(request_, &filtered_);
      bad_filter_results_ += filtered_.status == core::FilterStatus::kFilterFailed ||
                             filtered_.status == core::FilterStatus::kInvalidInput;
      const core::FlightSetpoint setpoint{state.q_i_D * filtered_.u, 0.0};  // eq. (des_vel)
      const double dt = has_sample_ ? sample->stamp_s - last_stamp_s_ : 0.0;
      has_sample_ = true;
      last_stamp_s_ = sample->stamp_s;
      command_ = controller_.Step(state, setpoint, dt);
    }
    plant_.Step(command_.rotors.speed_radps, wind_.Step());
  }

  /// Throws when the flight went wrong, so a broken loop cannot pass as a fast one.
  void Check(double min_climb_m) const {
    const sim::PlantState& s = plant_.state();
    if (!s.p_W_D.allFinite() || !s.v_W.allFinite()) throw std::runtime_error("non-finite state");
    if (const double climb_m = -s.p_W_D.z() - 0.2; climb_m < min_climb_m) {
      throw std::runtime_error("the drone climbed " + std::to_string(climb_m) + " m, not " +
                               std::to_string(min_climb_m));
    }
    if (bad_filter_results_ > 0) throw std::runtime_error("the CBF filter held or failed");
    if (plant_.invalid_command_count() > 0) throw std::runtime_error("NaN reached the rotors");
  }

  const sim::QuadrotorPlant& plant() const { return plant_; }

 private:
  // The loops are timed here, not the navigation: the IMU also measures the velocity.
  static sim::SimConfig Config(bool noisy_imu) {
    sim::SimConfig config;
    config.imu.model = sim::ImuModel::kIdealVelocity;
    if (!noisy_imu) {
      config.imu.velocity_noise_mps.setZero();
      config.imu.accel = {};
      config.imu.gyro = {};
      config.imu.attitude.magnetometer_noise_rad = 0.0;
      config.imu.attitude.heading_offset_rad = config.imu.attitude.heading_random_walk = 0.0;
    }
    return config;
  }

  static constexpr double kLiftOffHeight_m = 0.5;  // the base this far below the body: 0.3 m up
  inline static const Eigen::Vector3d kClimb{0.0, 0.0, -1.0};
  inline static const Eigen::Vector3d kTowardTarget{1.0, 0.0, 0.0};  // setting 1: along X_D

  sim::SimConfig config_;
  sim::World world_;
  sim::QuadrotorPlant plant_;
  sim::DrydenWind wind_;
  sim::ImuSensor imu_;
  core::RelativeNavigator navigator_;
  sim::IdealPoseSensor pose_sensor_;
  core::FlightController controller_;
  core::VisualLockingCbf barrier_;
  std::unique_ptr<core::SafetyFilter> filter_;
  core::FilterRequest request_;
  core::FilterResult filtered_;
  core::FlightCommand command_;
  bool has_sample_ = false;
  double last_stamp_s_ = 0.0;
  int bad_filter_results_ = 0;
};

/// Arg: 0 ideal IMU, 1 noisy IMU (the config's default).
void BM_ClosedLoopStep(benchmark::State& state) {
  const sim::ScopedFlushDenormals no_denormals;
  AscendingFlight flight(state.range(0) == 1);
  long steps = 0;
  for (auto _ : state) {
    flight.Step();
    if (++steps % 20000 == 0) {  // a fresh 20 s flight, so the drone stays near the robots
      flight.Check(0.3);
      flight.Reset();
    }
  }
  flight.Check(-1.0);
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(state.range(0) == 1 ? "noisy IMU" : "ideal IMU");
}
BENCHMARK(BM_ClosedLoopStep)->Arg(0)->Arg(1);

void BM_Flight60s(benchmark::State& state) {
  const sim::ScopedFlushDenormals no_denormals;
  AscendingFlight flight(state.range(0) == 1);
  for (auto _ : state) {
    flight.Reset();
    for (int i = 0; i < 60000; ++i) flight.Step();
    benchmark::DoNotOptimize(flight.plant().state());
  }
  flight.Check(1.0);  // 0.1 m/s at most, mostly upward: well over 1 m in 60 s
  state.SetItemsProcessed(60000 * state.iterations());
  state.SetLabel(state.range(0) == 1 ? "noisy IMU" : "ideal IMU");
}
BENCHMARK(BM_Flight60s)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// The denormal regression. A state decaying toward rest (rotors spinning down, a settled drone,
/// a converged controller) passes through the denormal range, where every floating-point
/// operation costs tens of times more. Here the state is put there and kept there (no drag, the
/// weight held by an external force, rotors commanded to a denormal speed), and one plant step
/// is timed. Arg 0: no guard; 1: the plant's own flush of state and inputs (the default);
/// 2: MXCSR flush-to-zero / denormals-are-zero only.
void BM_PlantStepDenormalState(benchmark::State& state) {
  const int guard = static_cast<int>(state.range(0));
  sim::QuadrotorParams params;
  params.flush_denormals = guard == 1;
  params.drag = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const sim::World world;
  sim::QuadrotorPlant plant(params, world);
  constexpr double kDenormal = 1e-310;  // below DBL_MIN = 2.2e-308
  sim::PlantState s;
  s.p_W_D = {3.0, 3.0, -3.0};
  s.v_W = {kDenormal, -kDenormal, 0.0};
  s.omega_D = {kDenormal, 2.0 * kDenormal, -kDenormal};
  s.rotor_speed_radps.setConstant(kDenormal);
  plant.Reset(s);
  plant.SetExternalWrench({0.0, 0.0, -params.mass_kg * core::kGravity_mps2}, Eigen::Vector3d::Zero());
  std::optional<sim::ScopedFlushDenormals> mxcsr;
  if (guard == 2) mxcsr.emplace();
  const Eigen::Vector4d cmd = Eigen::Vector4d::Constant(kDenormal);
  for (auto _ : state) plant.Step(cmd, Eigen::Vector3d::Zero());
  const bool still_denormal = std::fpclassify(plant.state().omega_D.x()) == FP_SUBNORMAL;
  if (!plant.state().p_W_D.allFinite() || still_denormal != (guard == 0)) {
    state.SkipWithError("the state did not stay (un)flushed as this variant expects");
  }
  state.SetLabel(guard == 0 ? "unguarded" : guard == 1 ? "state flush" : "MXCSR FTZ/DAZ");
}
BENCHMARK(BM_PlantStepDenormalState)->Arg(0)->Arg(1)->Arg(2);

}  // namespace
}  // namespace cbfnav

BENCHMARK_MAIN();
