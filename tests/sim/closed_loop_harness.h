#pragma once

// The plant, wind, IMU, navigator and the inner loops wired together for the closed-loop tests.
#include <functional>

#include "cbfnav/core/control/flight_controller.h"
#include "cbfnav/core/navigation/relative_navigator.h"
#include "cbfnav/sim/plant/denormals.h"
#include "cbfnav/sim/plant/quadrotor_plant.h"
#include "cbfnav/sim/sensors/imu_sensor.h"
#include "cbfnav/sim/sim_config.h"
#include "cbfnav/sim/wind/dryden_wind.h"

namespace cbfnav::sim::testing {

/// The IMU with the velocity measurement (the loops are tested here, not the navigation: no
/// markers to aid it) and the flight controller's frame N aligned with W (setpoints are in W),
/// its other errors as configured.
inline ImuParams WithVelocity(ImuParams imu) {
  imu.model = ImuModel::kIdealVelocity;
  imu.attitude.heading_offset_rad = imu.attitude.heading_random_walk = 0.0;
  return imu;
}

/// No wind, ideal sensors: for tests that isolate one effect.
inline SimConfig CalmConfig() {
  SimConfig config;
  config.wind.mean_speed_mps = 0.0;
  config.wind.turbulence = false;
  ImuParams& imu = config.imu;
  imu = WithVelocity(imu);
  imu.velocity_noise_mps.setZero();
  imu.accel = {};
  imu.gyro = {};
  imu.attitude.magnetometer_noise_rad = 0.0;
  return config;
}

/// Only white noise on the IMU: 1 cm/s on the velocity, the BMI088's noise densities.
inline ImuParams NoisyWithoutBiases() {
  ImuParams imu = WithVelocity(ImuParams{});
  imu.accel.turn_on_bias_sigma = imu.accel.bias_random_walk = 0.0;
  imu.accel.scale_error_sigma = imu.accel.misalignment_sigma_rad = 0.0;
  imu.gyro.turn_on_bias_sigma = imu.gyro.bias_random_walk = 0.0;
  imu.gyro.scale_error_sigma = imu.gyro.misalignment_sigma_rad = 0.0;
  return imu;
}

/// A drone hovering in free air, far from the robots: over open ground 3.4 m below.
inline PlantState InFreeAir() {
  PlantState s;
  s.p_W_D = {3.0, 3.0, -3.0};
  return s;
}

/// Wind -> plant, IMU -> navigator -> FlightController -> rotors, all at the plant rate (the IMU's
/// rate permitting: the controller runs on each new IMU sample with dt since the previous one).
/// The state is the navigator's in its frame N, which the velocity setpoint is given in.
class ClosedLoop {
 public:
  ClosedLoop(const SimConfig& config, const core::FlightControllerParams& controller,
             const PlantState& initial)
      : world_(config.world),
        plant_(config.plant, world_),
        wind_(config.wind, config.plant.dt_s()),
        imu_(config.imu),
        controller_(controller) {
    plant_.Reset(initial);
  }

  /// Called on every IMU sample before the navigator sees it (to inject faults).
  std::function<void(core::ImuSample*)> corrupt_sample;

  void Step(const Eigen::Vector3d& v_des_W, double yaw_des_rad = 0.0) {
    if (std::optional<core::ImuSample> sample = imu_.Poll(plant_.time_s(), plant_)) {
      if (corrupt_sample) corrupt_sample(&*sample);
      navigator_.AddImu(*sample);
      const double dt = has_sample_ ? sample->stamp_s - last_stamp_s_ : 0.0;
      has_sample_ = true;
      last_stamp_s_ = sample->stamp_s;
      command_ = controller_.Step(navigator_.StateIn(core::RobotFrame::kBase),
                                  {v_des_W, yaw_des_rad}, dt);
    }
    plant_.Step(command_.rotors.speed_radps, wind_.Step());
  }

  /// Steps for duration_s, calling `each` after every step.
  void Run(double duration_s, const Eigen::Vector3d& v_des_W,
           const std::function<void(const ClosedLoop&)>& each = {}, double yaw_des_rad = 0.0) {
    const ScopedFlushDenormals no_denormals;
    const long steps = std::lround(duration_s / plant_.dt_s());
    for (long i = 0; i < steps; ++i) {
      Step(v_des_W, yaw_des_rad);
      if (each) each(*this);
    }
  }

  const QuadrotorPlant& plant() const { return plant_; }
  QuadrotorPlant& plant() { return plant_; }
  const core::FlightController& controller() const { return controller_; }
  const core::FlightCommand& command() const { return command_; }
  const DrydenWind& wind() const { return wind_; }
  const core::RelativeNavigator& navigator() const { return navigator_; }

 private:
  World world_;
  QuadrotorPlant plant_;
  DrydenWind wind_;
  ImuSensor imu_;
  core::RelativeNavigator navigator_;
  core::FlightController controller_;
  core::FlightCommand command_;
  bool has_sample_ = false;
  double last_stamp_s_ = 0.0;
};

}  // namespace cbfnav::sim::testing
