#include "cbfnav/sim/faults/faulty_imu.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "schedule.h"

namespace cbfnav::sim {

FaultyImu::FaultyImu(const ImuParams& params, const FaultSpec& spec, std::uint64_t seed)
    : imu_(params), spec_(spec), seed_(seed) {
  if (std::string why = spec_.Validate(); !why.empty()) {
    throw std::invalid_argument("faults." + why);
  }
  std::sort(spec_.nan_imu_at_s.begin(), spec_.nan_imu_at_s.end());
  Reset();
}

void FaultyImu::Reset() {
  imu_.Reset();
  rng_.seed(seed_);
  uniform_.reset();
  next_nan_ = 0;
  nan_samples_ = 0;
}

std::optional<core::ImuSample> FaultyImu::Poll(double t_s, const QuadrotorPlant& plant) {
  std::optional<core::ImuSample> sample = imu_.Poll(t_s, plant);
  if (!sample) return sample;
  const double u = uniform_(rng_);
  const bool scheduled = TakeScheduled(spec_.nan_imu_at_s, &next_nan_, sample->stamp_s);
  if (!scheduled && u >= spec_.nan_imu_probability) return sample;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  switch (nan_samples_++ % 3) {
    case 0: sample->specific_force_D.x() = kNaN; break;
    case 1: sample->q_N_D.w() = kNaN; break;
    default: sample->omega_D.z() = kNaN; break;
  }
  return sample;
}

}  // namespace cbfnav::sim
