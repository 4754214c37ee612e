#include "sitl_vehicle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace cbfnav::app {
namespace {

namespace px4 = mavlink::px4;

constexpr double kGravity = core::kGravity_mps2;
constexpr double kPositionLoopPeriod_s = 0.01;  // the hold/land loop, as PX4's at 100 Hz
constexpr double kLandedSpeed_mps = 0.1;
constexpr double kLandedTime_s = 1.0;

sim::WindParams SeededWind(const sim::MissionScenario& s) {
  sim::WindParams wind = s.sim.wind;
  wind.seed = sim::DeriveSeed(s.seed, 1);  // the index MissionSimulation gives the wind
  return wind;
}

// The flight controller's IMU; its frame N is NED: its heading from W's is where W's x axis
// points from north.
sim::ImuParams SeededImu(const sim::MissionScenario& s, double heading_W_rad) {
  sim::ImuParams imu = s.sim.imu;
  imu.seed = sim::DeriveSeed(s.seed, 2);
  imu.attitude.heading_offset_rad = heading_W_rad;
  return imu;
}

}  // namespace

const char* ToString(VehicleMode mode) {
  switch (mode) {
    case VehicleMode::kHold: return "AUTO.LOITER";
    case VehicleMode::kOffboard: return "OFFBOARD";
    case VehicleMode::kLand: return "AUTO.LAND";
  }
  return "?";
}

SitlVehicle::SitlVehicle(const sim::MissionScenario& scenario, const Px4LinkConfig& config)
    : config_(config),
      world_(scenario.sim.world),
      plant_(scenario.sim.plant, world_),
      wind_(SeededWind(scenario), scenario.sim.plant.dt_s()),
      imu_(SeededImu(scenario, config.vehicle.heading_rad)),
      attitude_(scenario.autopilot.flight.attitude),
      mixer_(scenario.autopilot.flight.mixer),
      mass_kg_(scenario.sim.plant.mass_kg) {
  if (const std::string why = config.thrust.Validate(); !why.empty()) {
    throw std::invalid_argument("thrust_model." + why);
  }
  plant_.Reset(plant_.RestingState(scenario.start_xy_W_m.x(), scenario.start_xy_W_m.y(), 0.0,
                                   scenario.start_yaw_rad));
  // PX4's local origin is where its estimator started: the drone's start on the base.
  ned_.heading_W_rad = config.vehicle.heading_rad;
  ned_.p_NED_W = -ned_.VectorToNed(plant_.state().p_W_D);
  hold_p_W_ = plant_.state().p_W_D;
  hold_yaw_rad_ = scenario.start_yaw_rad;
  start_z_W_ = plant_.state().p_W_D.z();
}

double SitlVehicle::setpoint_age_s() const {
  return q_W_des_ ? time_s() - last_setpoint_s_ : std::numeric_limits<double>::infinity();
}

std::uint32_t SitlVehicle::custom_mode() const {
  switch (mode_) {
    case VehicleMode::kOffboard: return px4::CustomMode(px4::MainMode::kOffboard);
    case VehicleMode::kLand: return px4::CustomMode(px4::MainMode::kAuto, px4::AutoSubMode::kLand);
    case VehicleMode::kHold: break;
  }
  return px4::CustomMode(px4::MainMode::kAuto, px4::AutoSubMode::kLoiter);
}

bool SitlVehicle::OnGround() const { return plant_.contact().feet_in_contact() > 0; }

bool SitlVehicle::FlightOver(double settle_s) const {
  return was_armed_ && !armed_ && time_s() - disarmed_since_s_ >= settle_s;
}

void SitlVehicle::Disarm(const std::string& why) {
  armed_ = false;
  disarmed_since_s_ = time_s();
  disarmed_on_ = sim::Surface::kNone;
  for (int foot = 0; foot < 4 && disarmed_on_ == sim::Surface::kNone; ++foot) {
    disarmed_on_ = plant_.contact().foot_surface(foot);
  }
  events_.push_back({time_s(), "disarmed (" + why + ")", std::min(setpoint_age_s(), 1e6)});
}

void SitlVehicle::SetMode(VehicleMode mode, bool failsafe, const std::string& why) {
  if (mode != mode_ || failsafe != failsafe_) {
    std::ostringstream what;
    what << (failsafe ? "failsafe: " : "mode: ") << ToString(mode) << " (" << why << ")";
    events_.push_back({time_s(), what.str(), std::min(setpoint_age_s(), 1e6)});
  }
  if (mode != VehicleMode::kOffboard && mode_ == VehicleMode::kOffboard) {
    // Hold where the vehicle is now, at its heading.
    hold_p_W_ = plant_.state().p_W_D;
    hold_yaw_rad_ = core::HeadingOf(plant_.state().q_W_D.toRotationMatrix());
    velocity_integral_.setZero();
  }
  mode_ = mode;
  failsafe_ = failsafe;
  mode_since_s_ = time_s();
}

mavlink::CommandAck SitlVehicle::Command(const mavlink::CommandLong& c) {
  mavlink::CommandAck ack;
  ack.command = c.command;
  ack.result = px4::kResultUnsupported;
  if (c.command == px4::kCmdDoSetMode) {
    const auto main = static_cast<std::uint8_t>(c.param[1]);
    const auto sub = static_cast<std::uint8_t>(c.param[2]);
    if ((static_cast<int>(c.param[0]) & px4::kModeFlagCustomModeEnabled) == 0) {
      ack.result = px4::kResultDenied;
    } else if (main == static_cast<std::uint8_t>(px4::MainMode::kOffboard)) {
      // PX4 enters OFFBOARD only while setpoints arrive.
      if (setpoint_age_s() <= config_.vehicle.offboard_loss_timeout_s) {
        SetMode(VehicleMode::kOffboard, false, "commanded");
        ack.result = px4::kResultAccepted;
      } else {
        ack.result = px4::kResultTemporarilyRejected;
      }
    } else if (main == static_cast<std::uint8_t>(px4::MainMode::kAuto) &&
               (sub == static_cast<std::uint8_t>(px4::AutoSubMode::kLoiter) ||
                sub == static_cast<std::uint8_t>(px4::AutoSubMode::kLand))) {
      SetMode(sub == static_cast<std::uint8_t>(px4::AutoSubMode::kLand) ? VehicleMode::kLand
                                                                        : VehicleMode::kHold,
              false, "commanded");
      ack.result = px4::kResultAccepted;
    }
  } else if (c.command == px4::kCmdComponentArmDisarm) {
    const bool arm = c.param[0] > 0.5f;
    const bool forced = std::fabs(c.param[1] - 21196.0f) < 0.5f;
    if (arm) {
      const bool ok = armed_ || (OnGround() && (mode_ != VehicleMode::kOffboard ||
                                                setpoint_age_s() <= config_.vehicle.offboard_loss_timeout_s));
      if (ok && !armed_) {
        armed_ = was_armed_ = true;
        attitude_.Reset();
        events_.push_back({time_s(), "armed", std::min(setpoint_age_s(), 1e6)});
      }
      ack.result = ok ? px4::kResultAccepted : px4::kResultDenied;
    } else {
      const bool ok = !armed_ || OnGround() || forced;
      if (ok && armed_) Disarm("commanded");
      ack.result = ok ? px4::kResultAccepted : px4::kResultDenied;
    }
  }
  return ack;
}

void SitlVehicle::Receive(const mavlink::Decoded& frame, std::vector<mavlink::Message>* replies) {
  if (const auto* s = std::get_if<mavlink::SetAttitudeTarget>(&frame.message)) {
    const auto q_NED_des = px4::AttitudeSetpointFromPx4(*s);
    const double thrust_N = px4::ThrustToNewtons(s->thrust, config_.thrust);
    if (!q_NED_des || !std::isfinite(s->thrust) || (s->type_mask & 128) != 0) {
      ++invalid_setpoints_;  // not flown: an attitude setpoint without an attitude
      return;
    }
    q_W_des_ = ned_.AttitudeFromNed(*q_NED_des);
    setpoint_thrust_N_ = thrust_N;
    last_setpoint_s_ = time_s();
    setpoint_times_.push_back(time_s());
  } else if (const auto* c = std::get_if<mavlink::CommandLong>(&frame.message)) {
    ++commands_;
    mavlink::CommandAck ack = Command(*c);
    ack.target_system = frame.system_id;
    ack.target_component = frame.component_id;
    replies->push_back(ack);
  }
}

Eigen::Vector4d SitlVehicle::HoldOrLand(const core::InertialState& imu_W) {
  // PX4's hold and land, simplified: a position P loop into a velocity PI loop with the
  // vehicle's hover thrust, at 100 Hz; the attitude loop flies the force at every step.
  const double dt = plant_.dt_s();
  if (time_s() + 1e-9 >= next_position_loop_s_) {
    next_position_loop_s_ = time_s() + kPositionLoopPeriod_s;
    const sim::PlantState& x = plant_.state();
    Eigen::Vector3d v_des = 1.0 * (hold_p_W_ - x.p_W_D);
    if (mode_ == VehicleMode::kLand) v_des.z() = config_.vehicle.land_speed_mps;
    const double speed = v_des.head<2>().norm();
    if (speed > 1.0) v_des.head<2>() *= 1.0 / speed;
    v_des.z() = std::clamp(v_des.z(), -1.0, 1.0);
    const Eigen::Vector3d e = v_des - x.v_W;
    velocity_integral_ = (velocity_integral_ + kPositionLoopPeriod_s * e).cwiseMax(-2.0).cwiseMin(2.0);
    hold_tau_W_ = mass_kg_ * (3.0 * e + 1.0 * velocity_integral_ + core::GravityVector());
  }
  const core::AttitudeCommand a =
      attitude_.Step(core::MakeAttitudeInput(imu_W, hold_tau_W_, hold_yaw_rad_, dt));
  return mixer_.Mix(a.thrust_N, a.torque_D).speed_radps;
}

Eigen::Vector4d SitlVehicle::Control() {
  if (!armed_ || !imu_W_) return Eigen::Vector4d::Zero();
  if (mode_ == VehicleMode::kOffboard) {
    core::AttitudeSetpointInput in;
    in.q_i_D = imu_W_->q_i_D;
    in.omega_D = imu_W_->omega_D;
    in.q_i_des = q_W_des_.value_or(Eigen::Quaterniond::Identity());
    in.thrust_N = setpoint_thrust_N_;
    in.dt_s = plant_.dt_s();
    const core::AttitudeCommand a = attitude_.StepSetpoint(in);
    if (a.thrust_N <= 0.0) return Eigen::Vector4d::Zero();  // thrust 0: motors idle
    return mixer_.Mix(a.thrust_N, a.torque_D).speed_radps;
  }
  return HoldOrLand(*imu_W_);
}

void SitlVehicle::Publish(std::vector<mavlink::Message>* out) {
  const double t = time_s();
  const auto ms = static_cast<std::uint32_t>(std::llround(t * 1e3));
  const sim::PlantState& x = plant_.state();
  const core::ImuSample& imu = *imu_sample_;
  if (t + 1e-9 >= next_heartbeat_s_) {
    next_heartbeat_s_ = t + 1.0;
    mavlink::Heartbeat h;
    h.type = px4::kTypeQuadrotor;
    h.autopilot = px4::kAutopilotPx4;
    h.base_mode = px4::kModeFlagCustomModeEnabled | (armed_ ? px4::kModeFlagSafetyArmed : 0);
    h.custom_mode = custom_mode();
    h.system_status = failsafe_ ? px4::kStateCritical : armed_ ? px4::kStateActive : px4::kStateStandby;
    out->push_back(h);
  }
  if (t + 1e-9 >= next_attitude_s_) {
    next_attitude_s_ += 1.0 / config_.vehicle.attitude_rate_hz;
    const Eigen::Quaterniond q = imu.q_N_D.normalized();  // the estimator's, in N = NED
    mavlink::AttitudeQuaternion a;
    a.time_boot_ms = ms;
    a.q1 = static_cast<float>(q.w());
    a.q2 = static_cast<float>(q.x());
    a.q3 = static_cast<float>(q.y());
    a.q4 = static_cast<float>(q.z());
    a.rollspeed = static_cast<float>(imu.omega_D.x());
    a.pitchspeed = static_cast<float>(imu.omega_D.y());
    a.yawspeed = static_cast<float>(imu.omega_D.z());
    out->push_back(a);
  }
  if (t + 1e-9 >= next_position_s_) {
    next_position_s_ += 1.0 / config_.vehicle.position_rate_hz;
    const Eigen::Vector3d p = ned_.PositionToNed(x.p_W_D);
    const Eigen::Vector3d v = ned_.VectorToNed(imu_W_->v_i);
    out->push_back(mavlink::LocalPositionNed{
        ms, static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()),
        static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())});
  }
  if (t + 1e-9 >= next_imu_s_) {
    next_imu_s_ += 1.0 / config_.vehicle.imu_rate_hz;
    // The IMU's specific force and rate, with the BMI088's errors (sim::ImuSensor).
    mavlink::HighresImu h;
    h.time_usec = static_cast<std::uint64_t>(std::llround(t * 1e6));
    h.xacc = static_cast<float>(imu.specific_force_D.x());
    h.yacc = static_cast<float>(imu.specific_force_D.y());
    h.zacc = static_cast<float>(imu.specific_force_D.z());
    h.xgyro = static_cast<float>(imu.omega_D.x());
    h.ygyro = static_cast<float>(imu.omega_D.y());
    h.zgyro = static_cast<float>(imu.omega_D.z());
    h.fields_updated = 0x3F;  // accelerometer and gyroscope
    if (unsent_baro_m_) {
      // Above sea level, as PX4 publishes it; flagged only in the message after a new reading.
      h.pressure_alt = static_cast<float>(config_.vehicle.field_elevation_m + *unsent_baro_m_);
      h.fields_updated |= px4::kHighresImuUpdatedPressureAlt;
      unsent_baro_m_.reset();
    }
    out->push_back(h);
  }
}

void SitlVehicle::Step(std::vector<mavlink::Message>* telemetry) {
  const double t = time_s();
  if (const auto sample = imu_.Poll(t, plant_)) {
    imu_sample_ = *sample;
    if (sample->baro_altitude_m) unsent_baro_m_ = sample->baro_altitude_m;
    // What the vehicle's own loops fly on: its estimator's attitude and its gyro; and, for its
    // hold and land failsafe, the true velocity (a real PX4 without GPS or flow has none: our
    // vehicle is kinder there, docs/hardware.md).
    core::InertialState state;
    state.stamp_s = sample->stamp_s;
    state.q_i_D = ned_.AttitudeFromNed(sample->q_N_D);
    state.omega_D = sample->omega_D;
    state.v_i = plant_.state().v_W;
    imu_W_ = state;
  }
  if (mode_ == VehicleMode::kOffboard &&
      setpoint_age_s() > config_.vehicle.offboard_loss_timeout_s) {
    std::ostringstream why;
    why << "no setpoint for " << setpoint_age_s() << " s > COM_OF_LOSS_T "
        << config_.vehicle.offboard_loss_timeout_s << " s";
    SetMode(VehicleMode::kHold, armed_, why.str());
  }
  if (failsafe_ && mode_ == VehicleMode::kHold &&
      t - mode_since_s_ >= config_.vehicle.hold_before_land_s) {
    SetMode(VehicleMode::kLand, true, "held " + std::to_string(config_.vehicle.hold_before_land_s) + " s");
  }
  if (armed_ && mode_ == VehicleMode::kLand) {
    const bool still = OnGround() && plant_.state().v_W.norm() < kLandedSpeed_mps;
    if (!still) still_since_s_ = -1.0;
    else if (still_since_s_ < 0.0) still_since_s_ = t;
    if (still_since_s_ >= 0.0 && t - still_since_s_ >= kLandedTime_s) Disarm("landed");
  }
  const Eigen::Vector4d rotors = Control();
  plant_.Step(rotors.allFinite() ? rotors : Eigen::Vector4d::Zero(), wind_.Step());
  if (plant_.state().p_W_D.z() < start_z_W_ - 0.25) flew_ = true;  // z-down: above the start
  if (plant_.contact().touchdown_count() > touchdowns_seen_) {
    touchdowns_seen_ = plant_.contact().touchdown_count();
    if (flew_ && !landing_touchdown_) landing_touchdown_ = plant_.contact().last_touchdown();
  }
  if (imu_W_) Publish(telemetry);
}

}  // namespace cbfnav::app
