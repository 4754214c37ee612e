#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cbfnav/mavlink/codec.h"
#include "cbfnav/mavlink/px4.h"
#include "px4_link_config.h"

namespace cbfnav::app {

/// Where the companion computer is in PX4's offboard protocol.
enum class SessionState {
  kConnecting,          ///< waiting for the vehicle's HEARTBEAT and telemetry
  kStreaming,           ///< idle setpoints, before asking for OFFBOARD (PX4 wants > 1 s of them)
  kRequestingOffboard,  ///< DO_SET_MODE(OFFBOARD) sent, waiting for its COMMAND_ACK
  kArming,              ///< COMPONENT_ARM_DISARM(1) sent (only with --arm)
  kWaitingForArm,       ///< in OFFBOARD, waiting for someone else to arm (without --arm)
  kFlying,              ///< the autopilot's setpoints
  kDisarming,           ///< landed: COMPONENT_ARM_DISARM(0) sent (only with --arm)
  kDone,                ///< landed and disarmed
  kFailed,              ///< the vehicle refused, or left OFFBOARD: we stopped commanding
  kLinkLost,            ///< no HEARTBEAT or telemetry within the timeout: we stopped sending
};
const char* ToString(SessionState state);

/// PX4's offboard rules as a state machine over vehicle time: stream setpoints for
/// stream_before_mode_s, ask for OFFBOARD with COMMAND_LONG and wait for the COMMAND_ACK (again
/// after command_timeout_s, up to command_attempts times), arm only when allowed to, fly, disarm
/// once landed. It watches the link: no HEARTBEAT or no telemetry for telemetry_timeout_s and it
/// stops (kLinkLost). A dry run commands nothing: it flies (computes) from the first telemetry
/// on and never asks for a mode or arming. Every transition is logged with its time.
class OffboardSession {
 public:
  using Log = std::function<void(double t_s, const std::string& what)>;

  OffboardSession(const OffboardTiming& timing, bool arm, bool dry_run, Log log);

  /// A frame from the link at vehicle time t_s.
  void OnMessage(const mavlink::Decoded& frame, double t_s);

  /// What to do at this position step.
  struct Actions {
    bool send_setpoint = false;   ///< stream a setpoint now
    bool autopilot_flies = false;  ///< the setpoint is the autopilot's (else idle, zero thrust)
    std::vector<mavlink::CommandLong> commands;  ///< to send now
  };
  Actions Update(double t_s, bool mission_landed);

  SessionState state() const { return state_; }
  bool finished() const {
    return state_ == SessionState::kDone || state_ == SessionState::kFailed ||
           state_ == SessionState::kLinkLost;
  }
  const std::string& error() const { return error_; }
  std::uint8_t target_system() const { return target_system_; }
  std::uint8_t target_component() const { return target_component_; }
  bool vehicle_armed() const { return armed_; }
  std::uint32_t vehicle_mode() const { return custom_mode_; }
  /// When the autopilot started flying, vehicle time.
  std::optional<double> flying_since_s() const { return flying_since_s_; }

 private:
  void Enter(SessionState next, double t_s, const std::string& why);
  void Fail(SessionState next, double t_s, const std::string& why);
  void Send(const mavlink::CommandLong& command, double t_s, Actions* actions);

  OffboardTiming timing_;
  bool arm_;
  bool dry_run_;
  Log log_;
  SessionState state_ = SessionState::kConnecting;
  std::string error_;
  std::optional<double> last_heartbeat_s_;
  std::optional<double> last_telemetry_s_;
  std::uint8_t target_system_ = 0;
  std::uint8_t target_component_ = 0;
  bool armed_ = false;
  std::uint32_t custom_mode_ = 0;
  bool offboard_seen_ = false;   ///< a HEARTBEAT in OFFBOARD since we asked for it
  double state_since_s_ = 0.0;
  std::optional<double> landed_since_s_;
  std::optional<double> flying_since_s_;
  // The command waiting for its acknowledgement.
  std::optional<mavlink::CommandLong> pending_;
  double pending_sent_s_ = 0.0;
  int pending_attempts_ = 0;
  std::optional<std::uint8_t> ack_result_;
};

}  // namespace cbfnav::app
