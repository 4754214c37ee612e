#pragma once

// The plant, wind, IMU and the inner loops wired together for the closed-loop tests.
#include <functional>

#include "cbfnav/core/control/flight_controller.h"
#include "cbfnav/sim/plant/denormals.h"
#include "cbfnav/sim/plant/quadrotor_plant.h"
#include "cbfnav/sim/sensors/imu_sensor.h"
#include "cbfnav/sim/sim_config.h"
#include "cbfnav/sim/wind/dryden_wind.h"

namespace cbfnav::sim::testing {

/// No wind, ideal sensors: for tests that isolate one effect.
inline SimConfig CalmConfig() {
  SimConfig config;
  config.wind.mean_speed_mps = 0.0;
  config.wind.turbulence = false;
  config.imu.velocity_noise_mps.setZero();
  config.imu.attitude_noise_rad = 0.0;
  config.imu.gyro_noise_radps = 0.0;
  return config;
}

/// A drone hovering in free air, far from the robots: over open ground 3.4 m below.
inline PlantState InFreeAir() {
  PlantState s;
  s.p_W_D = {3.0, 3.0, -3.0};
  return s;
}

/// Wind -> plant, IMU -> FlightController -> rotors, all at the plant rate (the IMU's rate
/// permitting: the controller runs on each new IMU sample with dt since the previous one).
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

  /// Called on every IMU sample before the controller sees it (to inject faults).
  std::function<void(core::InertialState*)> corrupt_sample;

  void Step(const Eigen::Vector3d& v_des_W, double yaw_des_rad = 0.0) {
    if (std::optional<core::InertialState> sample = imu_.Poll(plant_.time_s(), plant_.state())) {
      if (corrupt_sample) corrupt_sample(&*sample);
      const double dt = has_sample_ ? sample->stamp_s - last_stamp_s_ : 0.0;
      has_sample_ = true;
      last_stamp_s_ = sample->stamp_s;
      command_ = controller_.Step(*sample, {v_des_W, yaw_des_rad}, dt);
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

 private:
  World world_;
  QuadrotorPlant plant_;
  DrydenWind wind_;
  ImuSensor imu_;
  core::FlightController controller_;
  core::FlightCommand command_;
  bool has_sample_ = false;
  double last_stamp_s_ = 0.0;
};

}  // namespace cbfnav::sim::testing
