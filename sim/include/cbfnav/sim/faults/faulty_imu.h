#pragma once

#include <cstdint>
#include <optional>
#include <random>

#include "cbfnav/sim/faults/fault_spec.h"
#include "cbfnav/sim/sensors/imu_sensor.h"

namespace cbfnav::sim {

/// The IMU with the NaN faults of a FaultSpec: a faulty sample arrives with one field NaN, in
/// turn the specific force, the attitude quaternion and the body rate (so each input check is hit).
/// No allocation per Poll().
class FaultyImu {
 public:
  /// Throws std::invalid_argument when params or spec are invalid.
  FaultyImu(const ImuParams& params, const FaultSpec& spec, std::uint64_t seed);

  /// The sample taken at t_s (maybe with a NaN field), or nullopt when none is due.
  std::optional<core::ImuSample> Poll(double t_s, const QuadrotorPlant& plant);

  void Reset();

  int nan_samples() const { return nan_samples_; }

 private:
  ImuSensor imu_;
  FaultSpec spec_;
  std::uint64_t seed_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::size_t next_nan_ = 0;
  int nan_samples_ = 0;
};

}  // namespace cbfnav::sim
