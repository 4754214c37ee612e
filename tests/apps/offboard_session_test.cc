// PX4's offboard rules as the companion computer keeps them (OffboardSession), transition by
// transition, with synthetic vehicle messages on vehicle time.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "offboard_session.h"

namespace cbfnav::app {
namespace {

namespace px4 = mavlink::px4;

mavlink::Decoded From(const mavlink::Message& m) {
  mavlink::Decoded d;
  d.system_id = 1;
  d.component_id = 1;
  d.message = m;
  return d;
}

mavlink::Decoded Heartbeat(bool armed, px4::MainMode mode) {
  mavlink::Heartbeat h;
  h.type = px4::kTypeQuadrotor;
  h.autopilot = px4::kAutopilotPx4;
  h.base_mode = px4::kModeFlagCustomModeEnabled | (armed ? px4::kModeFlagSafetyArmed : 0);
  h.custom_mode = px4::CustomMode(mode, mode == px4::MainMode::kAuto ? px4::AutoSubMode::kLoiter
                                                                     : px4::AutoSubMode::kNone);
  return From(h);
}

mavlink::Decoded Ack(std::uint16_t command, std::uint8_t result) {
  mavlink::CommandAck a;
  a.command = command;
  a.result = result;
  return From(a);
}

class Session : public ::testing::Test {
 protected:
  Session() : session_(OffboardTiming{}, true, false, [this](double, const std::string& s) { log_.push_back(s); }) {}

  // Telemetry and a heartbeat every 10 ms from t_ to `until`, Update() at each step.
  OffboardSession::Actions Run(double until, bool armed = false,
                               px4::MainMode mode = px4::MainMode::kAuto, bool telemetry = true) {
    OffboardSession::Actions all;
    for (; t_ < until - 1e-9; t_ += 0.01) {
      if (static_cast<long>(t_ * 100 + 0.5) % 100 == 0) session_.OnMessage(Heartbeat(armed, mode), t_);
      if (telemetry) session_.OnMessage(From(mavlink::AttitudeQuaternion{}), t_);
      OffboardSession::Actions a = session_.Update(t_, false);
      all.send_setpoint |= a.send_setpoint;
      all.autopilot_flies = a.autopilot_flies;
      for (const auto& c : a.commands) all.commands.push_back(c);
    }
    return all;
  }

  OffboardSession session_;
  std::vector<std::string> log_;
  double t_ = 0.0;
};

TEST_F(Session, StreamsMoreThanASecondBeforeAskingForOffboard) {
  // GIVEN a vehicle sending HEARTBEAT and telemetry from t = 0
  OffboardSession::Actions a = Run(1.49);
  // THEN setpoints stream (idle ones), nothing is asked yet
  EXPECT_EQ(session_.state(), SessionState::kStreaming);
  EXPECT_TRUE(a.send_setpoint);
  EXPECT_FALSE(a.autopilot_flies);
  EXPECT_TRUE(a.commands.empty());
  // WHEN stream_before_mode_s (1.5 s) of streaming has passed
  a = Run(1.6);
  // THEN DO_SET_MODE with PX4's custom main mode OFFBOARD goes out, once
  ASSERT_EQ(a.commands.size(), 1u);
  EXPECT_EQ(a.commands[0].command, px4::kCmdDoSetMode);
  EXPECT_EQ(a.commands[0].param[1], 6.0f);
  EXPECT_EQ(session_.state(), SessionState::kRequestingOffboard);
}

TEST_F(Session, ArmsAfterTheModeIsAcknowledgedAndFliesAfterTheArmAck) {
  Run(2.6);
  session_.OnMessage(Ack(px4::kCmdDoSetMode, px4::kResultAccepted), t_);
  OffboardSession::Actions a = Run(2.7);
  ASSERT_EQ(a.commands.size(), 1u);
  EXPECT_EQ(a.commands[0].command, px4::kCmdComponentArmDisarm);
  EXPECT_EQ(a.commands[0].param[0], 1.0f);
  session_.OnMessage(Ack(px4::kCmdComponentArmDisarm, px4::kResultAccepted), t_);
  a = Run(2.8, true, px4::MainMode::kOffboard);
  EXPECT_EQ(session_.state(), SessionState::kFlying);
  EXPECT_TRUE(a.autopilot_flies);
  EXPECT_TRUE(a.send_setpoint);
}

TEST_F(Session, WithoutArmItWaitsForTheVehicleToBeArmed) {
  OffboardSession waiting(OffboardTiming{}, false, false, [](double, const std::string&) {});
  for (double t = 0.0; t < 2.6; t += 0.01) {
    waiting.OnMessage(Heartbeat(false, px4::MainMode::kAuto), t);
    waiting.OnMessage(From(mavlink::AttitudeQuaternion{}), t);
    waiting.Update(t, false);
  }
  waiting.OnMessage(Ack(px4::kCmdDoSetMode, px4::kResultAccepted), 2.6);
  const OffboardSession::Actions a = waiting.Update(2.61, false);
  EXPECT_TRUE(a.commands.empty());  // no ARM without --arm
  EXPECT_EQ(waiting.state(), SessionState::kWaitingForArm);
  waiting.OnMessage(Heartbeat(true, px4::MainMode::kOffboard), 3.0);
  waiting.OnMessage(From(mavlink::AttitudeQuaternion{}), 3.0);
  waiting.Update(3.01, false);
  EXPECT_EQ(waiting.state(), SessionState::kFlying);
}

TEST_F(Session, AMissingAckIsSentAgainThenGivenUpOn) {
  Run(1.6);
  // command_timeout_s 1 s, command_attempts 3: sent at 1.5, 2.51, 3.52, then failed at 4.53.
  const OffboardSession::Actions a = Run(6.0);
  EXPECT_EQ(a.commands.size(), 2u);
  EXPECT_EQ(session_.state(), SessionState::kFailed);
  EXPECT_NE(session_.error().find("no COMMAND_ACK for command 176 after 3 attempts"), std::string::npos)
      << session_.error();
}

TEST_F(Session, ARefusalFailsCleanly) {
  Run(2.6);
  session_.OnMessage(Ack(px4::kCmdDoSetMode, px4::kResultDenied), t_);
  Run(2.7);
  EXPECT_EQ(session_.state(), SessionState::kFailed);
  EXPECT_NE(session_.error().find("refused command 176 (MAV_RESULT 2)"), std::string::npos);
}

TEST_F(Session, NoTelemetryForTheTimeoutIsALostLink) {
  Run(1.0);
  // GIVEN heartbeats still coming but no telemetry for more than telemetry_timeout_s (1 s)
  Run(2.2, false, px4::MainMode::kAuto, false);
  EXPECT_EQ(session_.state(), SessionState::kLinkLost);
  EXPECT_NE(session_.error().find("no telemetry for"), std::string::npos) << session_.error();
  EXPECT_FALSE(session_.Update(t_, false).send_setpoint);  // it stopped sending
}

TEST_F(Session, LeavingOffboardStopsTheCommanding) {
  Run(2.6);
  session_.OnMessage(Ack(px4::kCmdDoSetMode, px4::kResultAccepted), t_);
  Run(2.7);
  session_.OnMessage(Ack(px4::kCmdComponentArmDisarm, px4::kResultAccepted), t_);
  Run(4.0, true, px4::MainMode::kOffboard);
  ASSERT_EQ(session_.state(), SessionState::kFlying);
  Run(5.5, true, px4::MainMode::kAuto);  // the vehicle's failsafe (or a pilot) took over
  EXPECT_EQ(session_.state(), SessionState::kFailed);
  EXPECT_NE(session_.error().find("left OFFBOARD (now AUTO.LOITER)"), std::string::npos);
}

TEST_F(Session, ADryRunFliesAtOnceAndCommandsNothing) {
  OffboardSession dry(OffboardTiming{}, true, true, [](double, const std::string&) {});
  bool sent = false, commanded = false, flew = false;
  for (double t = 0.0; t < 10.0; t += 0.01) {
    dry.OnMessage(Heartbeat(false, px4::MainMode::kAuto), t);
    dry.OnMessage(From(mavlink::AttitudeQuaternion{}), t);
    const OffboardSession::Actions a = dry.Update(t, false);
    sent |= a.send_setpoint;
    commanded |= !a.commands.empty();
    flew |= a.autopilot_flies;
  }
  EXPECT_TRUE(flew);
  EXPECT_FALSE(sent);
  EXPECT_FALSE(commanded);
}

}  // namespace
}  // namespace cbfnav::app
