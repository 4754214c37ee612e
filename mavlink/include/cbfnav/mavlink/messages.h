#pragma once

// The MAVLink v2 messages cbfnav speaks, from MAVLink's common message set (common.xml): plain
// structs, one per message, each listing its fields once, in wire order, in Visit(). That one
// list serves encoding, decoding, the CRC_EXTRA check (tests/mavlink) and the JSON the
// node-mavlink interop test compares. On the wire a message's base fields are sorted by the size
// of their type, largest first (stable for equal sizes); extension fields follow in the XML's
// order, unsorted. Units and frames are MAVLink's: NED and body FRD, SI (docs/hardware.md).

#include <array>
#include <cstdint>
#include <string_view>
#include <variant>

namespace cbfnav::mavlink {

/// Whether a field belongs to the message's original definition or is a MAVLink 2 extension
/// (not part of CRC_EXTRA; absent in older senders' frames, read as zero).
enum class FieldKind { kBase, kExtension };

/// HEARTBEAT (#0): who is there and in what mode.
struct Heartbeat {
  static constexpr std::uint32_t kId = 0;
  static constexpr std::uint8_t kCrcExtra = 50;
  static constexpr std::string_view kName = "HEARTBEAT";
  std::uint32_t custom_mode = 0;  ///< autopilot specific (PX4: main mode << 16 | sub mode << 24)
  std::uint8_t type = 0;          ///< MAV_TYPE
  std::uint8_t autopilot = 0;     ///< MAV_AUTOPILOT
  std::uint8_t base_mode = 0;     ///< MAV_MODE_FLAG bits
  std::uint8_t system_status = 0; ///< MAV_STATE
  std::uint8_t mavlink_version = 3;

  template <class Self, class V>
  static void Visit(Self& m, V&& v) {
    v(FieldKind::kBase, "uint32_t", "custom_mode", m.custom_mode);
    v(FieldKind::kBase, "uint8_t", "type", m.type);
    v(FieldKind::kBase, "uint8_t", "autopilot", m.autopilot);
    v(FieldKind::kBase, "uint8_t", "base_mode", m.base_mode);
    v(FieldKind::kBase, "uint8_t", "system_status", m.system_status);
    v(FieldKind::kBase, "uint8_t", "mavlink_version", m.mavlink_version);
  }
};

/// ATTITUDE_QUATERNION (#31): the vehicle's attitude, body FRD in local NED, and body rates.
struct AttitudeQuaternion {
  static constexpr std::uint32_t kId = 31;
  static constexpr std::uint8_t kCrcExtra = 246;
  static constexpr std::string_view kName = "ATTITUDE_QUATERNION";
  std::uint32_t time_boot_ms = 0;
  float q1 = 1.0f, q2 = 0.0f, q3 = 0.0f, q4 = 0.0f;  ///< w, x, y, z of R_NED^FRD
  float rollspeed = 0.0f, pitchspeed = 0.0f, yawspeed = 0.0f;  ///< body rates, rad/s
  std::array<float, 4> repr_offset_q{};  ///< extension; zero: no offset

  template <class Self, class V>
  static void Visit(Self& m, V&& v) {
    v(FieldKind::kBase, "uint32_t", "time_boot_ms", m.time_boot_ms);
    v(FieldKind::kBase, "float", "q1", m.q1);
    v(FieldKind::kBase, "float", "q2", m.q2);
    v(FieldKind::kBase, "float", "q3", m.q3);
    v(FieldKind::kBase, "float", "q4", m.q4);
    v(FieldKind::kBase, "float", "rollspeed", m.rollspeed);
    v(FieldKind::kBase, "float", "pitchspeed", m.pitchspeed);
    v(FieldKind::kBase, "float", "yawspeed", m.yawspeed);
    v(FieldKind::kExtension, "float", "repr_offset_q", m.repr_offset_q);
  }
};

/// LOCAL_POSITION_NED (#32): position and velocity in the local NED frame.
struct LocalPositionNed {
  static constexpr std::uint32_t kId = 32;
  static constexpr std::uint8_t kCrcExtra = 185;
  static constexpr std::string_view kName = "LOCAL_POSITION_NED";
  std::uint32_t time_boot_ms = 0;
  float x = 0.0f, y = 0.0f, z = 0.0f;     ///< m
  float vx = 0.0f, vy = 0.0f, vz = 0.0f;  ///< m/s

  template <class Self, class V>
  static void Visit(Self& m, V&& v) {
    v(FieldKind::kBase, "uint32_t", "time_boot_ms", m.time_boot_ms);
    v(FieldKind::kBase, "float", "x", m.x);
    v(FieldKind::kBase, "float", "y", m.y);
    v(FieldKind::kBase, "float", "z", m.z);
    v(FieldKind::kBase, "float", "vx", m.vx);
    v(FieldKind::kBase, "float", "vy", m.vy);
    v(FieldKind::kBase, "float", "vz", m.vz);
  }
};

/// COMMAND_LONG (#76): a command with seven float parameters.
struct CommandLong {
  static constexpr std::uint32_t kId = 76;
  static constexpr std::uint8_t kCrcExtra = 152;
  static constexpr std::string_view kName = "COMMAND_LONG";
  std::array<float, 7> param{};  ///< param1 .. param7
  std::uint16_t command = 0;     ///< MAV_CMD
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t confirmation = 0;

  template <class Self, class V>
  static void Visit(Self& m, V&& v) {
    static constexpr const char* kNames[7] = {"param1", "param2", "param3", "param4",
                                              "param5", "param6", "param7"};
    for (int i = 0; i < 7; ++i) v(FieldKind::kBase, "float", kNames[i], m.param[i]);
    v(FieldKind::kBase, "uint16_t", "command", m.command);
    v(FieldKind::kBase, "uint8_t", "target_system", m.target_system);
    v(FieldKind::kBase, "uint8_t", "target_component", m.target_component);
    v(FieldKind::kBase, "uint8_t", "confirmation", m.confirmation);
  }
};

/// COMMAND_ACK (#77): the answer to a command.
struct CommandAck {
  static constexpr std::uint32_t kId = 77;
  static constexpr std::uint8_t kCrcExtra = 143;
  static constexpr std::string_view kName = "COMMAND_ACK";
  std::uint16_t command = 0;  ///< MAV_CMD acknowledged
  std::uint8_t result = 0;    ///< MAV_RESULT
  std::uint8_t progress = 0;  ///< extensions from here on
  std::int32_t result_param2 = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;

  template <class Self, class V>
  static void Visit(Self& m, V&& v) {
    v(FieldKind::kBase, "uint16_t", "command", m.command);
    v(FieldKind::kBase, "uint8_t", "result", m.result);
    v(FieldKind::kExtension, "uint8_t", "progress", m.progress);
    v(FieldKind::kExtension, "int32_t", "result_param2", m.result_param2);
    v(FieldKind::kExtension, "uint8_t", "target_system", m.target_system);
    v(FieldKind::kExtension, "uint8_t", "target_component", m.target_component);
  }
};

/// SET_ATTITUDE_TARGET (#82): the offboard attitude setpoint (attitude of FRD in NED, body rates,
/// normalized collective thrust in [0, 1]).
struct SetAttitudeTarget {
  static constexpr std::uint32_t kId = 82;
  static constexpr std::uint8_t kCrcExtra = 49;
  static constexpr std::string_view kName = "SET_ATTITUDE_TARGET";
  std::uint32_t time_boot_ms = 0;
  std::array<float, 4> q{1.0f, 0.0f, 0.0f, 0.0f};  ///< w, x, y, z
  float body_roll_rate = 0.0f, body_pitch_rate = 0.0f, body_yaw_rate = 0.0f;  ///< rad/s
  float thrust = 0.0f;  ///< normalized, 0 .. 1
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t type_mask = 0;  ///< ATTITUDE_TARGET_TYPEMASK bits: what to ignore
  std::array<float, 3> thrust_body{};  ///< extension: 3D thrust in FRD, normalized

  template <class Self, class V>
  static void Visit(Self& m, V&& v) {
    v(FieldKind::kBase, "uint32_t", "time_boot_ms", m.time_boot_ms);
    v(FieldKind::kBase, "float", "q", m.q);
    v(FieldKind::kBase, "float", "body_roll_rate", m.body_roll_rate);
    v(FieldKind::kBase, "float", "body_pitch_rate", m.body_pitch_rate);
    v(FieldKind::kBase, "float", "body_yaw_rate", m.body_yaw_rate);
    v(FieldKind::kBase, "float", "thrust", m.thrust);
    v(FieldKind::kBase, "uint8_t", "target_system", m.target_system);
    v(FieldKind::kBase, "uint8_t", "target_component", m.target_component);
    v(FieldKind::kBase, "uint8_t", "type_mask", m.type_mask);
    v(FieldKind::kExtension, "float", "thrust_body", m.thrust_body);
  }
};

/// ATTITUDE_TARGET (#83): the attitude setpoint the vehicle is flying, as it reports it back.
struct AttitudeTarget {
  static constexpr std::uint32_t kId = 83;
  static constexpr std::uint8_t kCrcExtra = 22;
  static constexpr std::string_view kName = "ATTITUDE_TARGET";
  std::uint32_t time_boot_ms = 0;
  std::array<float, 4> q{1.0f, 0.0f, 0.0f, 0.0f};
  float body_roll_rate = 0.0f, body_pitch_rate = 0.0f, body_yaw_rate = 0.0f;
  float thrust = 0.0f;
  std::uint8_t type_mask = 0;

  template <class Self, class V>
  static void Visit(Self& m, V&& v) {
    v(FieldKind::kBase, "uint32_t", "time_boot_ms", m.time_boot_ms);
    v(FieldKind::kBase, "float", "q", m.q);
    v(FieldKind::kBase, "float", "body_roll_rate", m.body_roll_rate);
    v(FieldKind::kBase, "float", "body_pitch_rate", m.body_pitch_rate);
    v(FieldKind::kBase, "float", "body_yaw_rate", m.body_yaw_rate);
    v(FieldKind::kBase, "float", "thrust", m.thrust);
    v(FieldKind::kBase, "uint8_t", "type_mask", m.type_mask);
  }
};

/// HIGHRES_IMU (#105): the IMU in SI units, body FRD (specific force, angular rate).
struct HighresImu {
  static constexpr std::uint32_t kId = 105;
  static constexpr std::uint8_t kCrcExtra = 93;
  static constexpr std::string_view kName = "HIGHRES_IMU";
  std::uint64_t time_usec = 0;
  float xacc = 0.0f, yacc = 0.0f, zacc = 0.0f;     ///< specific force, m/s^2
  float xgyro = 0.0f, ygyro = 0.0f, zgyro = 0.0f;  ///< rad/s
  float xmag = 0.0f, ymag = 0.0f, zmag = 0.0f;     ///< gauss
  float abs_pressure = 0.0f, diff_pressure = 0.0f;  ///< hPa
  float pressure_alt = 0.0f;                       ///< m
  float temperature = 0.0f;                        ///< degC
  std::uint16_t fields_updated = 0;  ///< HIGHRES_IMU_UPDATED_FLAGS bits
  std::uint8_t id = 0;               ///< extension: which IMU

  template <class Self, class V>
  static void Visit(Self& m, V&& v) {
    v(FieldKind::kBase, "uint64_t", "time_usec", m.time_usec);
    v(FieldKind::kBase, "float", "xacc", m.xacc);
    v(FieldKind::kBase, "float", "yacc", m.yacc);
    v(FieldKind::kBase, "float", "zacc", m.zacc);
    v(FieldKind::kBase, "float", "xgyro", m.xgyro);
    v(FieldKind::kBase, "float", "ygyro", m.ygyro);
    v(FieldKind::kBase, "float", "zgyro", m.zgyro);
    v(FieldKind::kBase, "float", "xmag", m.xmag);
    v(FieldKind::kBase, "float", "ymag", m.ymag);
    v(FieldKind::kBase, "float", "zmag", m.zmag);
    v(FieldKind::kBase, "float", "abs_pressure", m.abs_pressure);
    v(FieldKind::kBase, "float", "diff_pressure", m.diff_pressure);
    v(FieldKind::kBase, "float", "pressure_alt", m.pressure_alt);
    v(FieldKind::kBase, "float", "temperature", m.temperature);
    v(FieldKind::kBase, "uint16_t", "fields_updated", m.fields_updated);
    v(FieldKind::kExtension, "uint8_t", "id", m.id);
  }
};

/// CAMERA_TRIGGER (#112): a camera exposure, stamped on the vehicle's clock, with its sequence
/// number (PX4's camera capture feedback). cbfnav's vehicle sends one per rendered frame.
struct CameraTrigger {
  static constexpr std::uint32_t kId = 112;
  static constexpr std::uint8_t kCrcExtra = 174;
  static constexpr std::string_view kName = "CAMERA_TRIGGER";
  std::uint64_t time_usec = 0;  ///< exposure time
  std::uint32_t seq = 0;        ///< image sequence number

  template <class Self, class V>
  static void Visit(Self& m, V&& v) {
    v(FieldKind::kBase, "uint64_t", "time_usec", m.time_usec);
    v(FieldKind::kBase, "uint32_t", "seq", m.seq);
  }
};

/// Any message the codec knows.
using Message = std::variant<Heartbeat, AttitudeQuaternion, LocalPositionNed, CommandLong,
                             CommandAck, SetAttitudeTarget, AttitudeTarget, HighresImu,
                             CameraTrigger>;

/// The message's id on the wire.
std::uint32_t MessageId(const Message& message);
/// Its name as common.xml spells it.
std::string_view MessageName(const Message& message);

}  // namespace cbfnav::mavlink
