#include "offboard_session.h"

#include <sstream>

namespace cbfnav::app {
namespace {

namespace px4 = mavlink::px4;

constexpr double kLandedSettle_s = 0.5;  // landed this long before disarming
constexpr double kWaitDisarm_s = 3.0;    // without --arm: the vehicle disarms itself

std::string Seconds(double s) {
  std::ostringstream out;
  out.precision(3);
  out << s << " s";
  return out.str();
}

}  // namespace

const char* ToString(SessionState state) {
  switch (state) {
    case SessionState::kConnecting: return "connecting";
    case SessionState::kStreaming: return "streaming";
    case SessionState::kRequestingOffboard: return "requesting_offboard";
    case SessionState::kArming: return "arming";
    case SessionState::kWaitingForArm: return "waiting_for_arm";
    case SessionState::kFlying: return "flying";
    case SessionState::kDisarming: return "disarming";
    case SessionState::kDone: return "done";
    case SessionState::kFailed: return "failed";
    case SessionState::kLinkLost: return "link_lost";
  }
  return "?";
}

OffboardSession::OffboardSession(const OffboardTiming& timing, bool arm, bool dry_run, Log log)
    : timing_(timing), arm_(arm), dry_run_(dry_run), log_(std::move(log)) {}

void OffboardSession::Enter(SessionState next, double t_s, const std::string& why) {
  if (next == state_) return;
  log_(t_s, std::string("offboard: ") + ToString(state_) + " -> " + ToString(next) + " (" + why + ")");
  state_ = next;
  state_since_s_ = t_s;
  if (next == SessionState::kFlying && !flying_since_s_) flying_since_s_ = t_s;
}

void OffboardSession::Fail(SessionState next, double t_s, const std::string& why) {
  error_ = why;
  Enter(next, t_s, why);
}

void OffboardSession::Send(const mavlink::CommandLong& command, double t_s, Actions* actions) {
  pending_ = command;
  pending_sent_s_ = t_s;
  ++pending_attempts_;
  ack_result_.reset();
  actions->commands.push_back(command);
}

void OffboardSession::OnMessage(const mavlink::Decoded& frame, double t_s) {
  if (const auto* h = std::get_if<mavlink::Heartbeat>(&frame.message)) {
    if (h->type == px4::kTypeOnboardController || h->autopilot == px4::kAutopilotInvalid) return;
    if (!last_heartbeat_s_) {
      target_system_ = frame.system_id;
      target_component_ = frame.component_id;
      log_(t_s, "vehicle: HEARTBEAT from system " + std::to_string(frame.system_id) +
                    ", component " + std::to_string(frame.component_id) + ", mode " +
                    px4::ModeName(h->custom_mode));
    }
    if (frame.system_id != target_system_) return;
    last_heartbeat_s_ = t_s;
    const bool armed = (h->base_mode & px4::kModeFlagSafetyArmed) != 0;
    if (armed != armed_ || h->custom_mode != custom_mode_) {
      log_(t_s, std::string("vehicle: ") + (armed ? "armed" : "disarmed") + ", mode " +
                    px4::ModeName(h->custom_mode));
    }
    armed_ = armed;
    custom_mode_ = h->custom_mode;
    if (px4::MainModeOf(custom_mode_) == static_cast<std::uint8_t>(px4::MainMode::kOffboard)) {
      offboard_seen_ = true;
    }
    return;
  }
  if (frame.system_id != target_system_ || !last_heartbeat_s_) return;
  if (const auto* ack = std::get_if<mavlink::CommandAck>(&frame.message)) {
    if (pending_ && ack->command == pending_->command) ack_result_ = ack->result;
    return;
  }
  if (std::holds_alternative<mavlink::AttitudeQuaternion>(frame.message) ||
      std::holds_alternative<mavlink::LocalPositionNed>(frame.message) ||
      std::holds_alternative<mavlink::HighresImu>(frame.message)) {
    last_telemetry_s_ = t_s;
  }
}

OffboardSession::Actions OffboardSession::Update(double t, bool mission_landed) {
  Actions a;
  if (finished()) return a;
  if (state_ != SessionState::kConnecting) {
    const double heartbeat_age = t - *last_heartbeat_s_;
    const double telemetry_age = t - last_telemetry_s_.value_or(*last_heartbeat_s_);
    const bool no_heartbeat = heartbeat_age > timing_.heartbeat_timeout_s;
    if (no_heartbeat || telemetry_age > timing_.telemetry_timeout_s) {
      Fail(SessionState::kLinkLost, t,
           "vehicle link lost: no " + std::string(no_heartbeat ? "HEARTBEAT" : "telemetry") +
               " for " + Seconds(no_heartbeat ? heartbeat_age : telemetry_age) + " (timeout " +
               Seconds(no_heartbeat ? timing_.heartbeat_timeout_s : timing_.telemetry_timeout_s) +
               "); stopped sending, the vehicle's failsafe is in charge");
      return a;
    }
  }
  // A command's acknowledgement, or its time-out.
  std::optional<std::uint8_t> result;
  if (pending_ && ack_result_) {
    result = ack_result_;
    const bool accepted = *result == px4::kResultAccepted;
    log_(t, "vehicle: COMMAND_ACK " + std::to_string(pending_->command) + " " +
                (accepted ? "accepted" : "result " + std::to_string(*result)));
  } else if (pending_ && t - pending_sent_s_ > timing_.command_timeout_s) {
    if (pending_attempts_ >= timing_.command_attempts) {
      Fail(SessionState::kFailed, t,
           "no COMMAND_ACK for command " + std::to_string(pending_->command) + " after " +
               std::to_string(pending_attempts_) + " attempts");
      return a;
    }
    log_(t, "offboard: no COMMAND_ACK for command " + std::to_string(pending_->command) +
                " within " + Seconds(timing_.command_timeout_s) + ", sending it again");
    Send(*pending_, t, &a);
  }
  const std::uint16_t command_id = pending_ ? pending_->command : 0;
  const bool accepted = result && *result == px4::kResultAccepted;
  const bool refused = result && !accepted && *result != px4::kResultTemporarilyRejected;
  if (result) {
    if (*result == px4::kResultTemporarilyRejected) {
      ack_result_.reset();  // sent again at the time-out
    } else {
      pending_.reset();
      pending_attempts_ = 0;
    }
  }
  if (refused) {
    Fail(SessionState::kFailed, t,
         "the vehicle refused command " + std::to_string(command_id) + " (MAV_RESULT " +
             std::to_string(*result) + "); stopped commanding");
    return a;
  }

  switch (state_) {
    case SessionState::kConnecting:
      if (last_heartbeat_s_ && last_telemetry_s_) {
        Enter(dry_run_ ? SessionState::kFlying : SessionState::kStreaming, t,
              dry_run_ ? "dry run: computing, commanding nothing" : "telemetry flowing");
      }
      break;
    case SessionState::kStreaming:
      if (t - state_since_s_ >= timing_.stream_before_mode_s) {
        Enter(SessionState::kRequestingOffboard, t,
              "streamed setpoints for " + Seconds(t - state_since_s_));
        offboard_seen_ = false;
        Send(px4::SetModeCommand(target_system_, target_component_, px4::MainMode::kOffboard), t, &a);
      }
      break;
    case SessionState::kRequestingOffboard:
      if (accepted) {
        if (arm_) {
          Enter(SessionState::kArming, t, "OFFBOARD accepted");
          Send(px4::ArmCommand(target_system_, target_component_, true), t, &a);
        } else {
          Enter(SessionState::kWaitingForArm, t, "OFFBOARD accepted; not arming without --arm");
        }
      }
      break;
    case SessionState::kArming:
      if (accepted) Enter(SessionState::kFlying, t, "armed");
      break;
    case SessionState::kWaitingForArm:
      if (armed_ && offboard_seen_) Enter(SessionState::kFlying, t, "the vehicle was armed");
      break;
    case SessionState::kFlying:
      if (!dry_run_ && offboard_seen_ &&
          px4::MainModeOf(custom_mode_) != static_cast<std::uint8_t>(px4::MainMode::kOffboard)) {
        Fail(SessionState::kFailed, t,
             "the vehicle left OFFBOARD (now " + px4::ModeName(custom_mode_) +
                 "); stopped commanding");
        return a;
      }
      if (!mission_landed) {
        landed_since_s_.reset();
      } else if (!landed_since_s_) {
        landed_since_s_ = t;
      } else if (dry_run_) {
        // nothing to disarm
      } else if (arm_ && t - *landed_since_s_ >= kLandedSettle_s) {
        Enter(SessionState::kDisarming, t, "landed");
        Send(px4::ArmCommand(target_system_, target_component_, false), t, &a);
      } else if (!arm_ && (!armed_ || t - *landed_since_s_ >= kWaitDisarm_s)) {
        Enter(SessionState::kDone, t, armed_ ? "landed; the vehicle is still armed" : "landed, disarmed");
      }
      break;
    case SessionState::kDisarming:
      if (accepted) Enter(SessionState::kDone, t, "disarmed");
      break;
    default:
      break;
  }
  a.autopilot_flies = state_ == SessionState::kFlying || state_ == SessionState::kDisarming ||
                      state_ == SessionState::kDone;
  a.send_setpoint = !dry_run_ && state_ != SessionState::kConnecting && !finished();
  if (state_ == SessionState::kDone) a.send_setpoint = false;
  return a;
}

}  // namespace cbfnav::app
