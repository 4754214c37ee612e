// cbfnav's MAVLink codec against an independent implementation, node-mavlink (pinned in
// tests/mavlink/node/package.json, installed by scripts/setup.sh): frames we encode decode there
// with the same field values, and frames it encodes decode here to the same values, byte for
// byte the same frames.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cbfnav/mavlink/codec.h"

namespace cbfnav::mavlink {
namespace {

using nlohmann::json;

// Our struct's fields as the peer names them (uint64 as a decimal string, as it prints BigInt).
struct ToJson {
  json* out;
  template <class T>
  static json Value(const T& v) {
    if constexpr (sizeof(T) == 8 && std::is_integral_v<T>) return std::to_string(v);
    else return v;
  }
  template <class T>
  void operator()(FieldKind, const char*, const char* name, const T& field) {
    if constexpr (requires { field.size(); }) {
      json array = json::array();
      for (const auto& e : field) array.push_back(Value(e));
      (*out)[name] = array;
    } else {
      (*out)[name] = Value(field);
    }
  }
};

json Fields(const Message& message) {
  json fields = json::object();
  std::visit([&](const auto& m) { std::decay_t<decltype(m)>::Visit(m, ToJson{&fields}); }, message);
  return fields;
}

std::string Hex(std::span<const std::uint8_t> bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (const std::uint8_t b : bytes) {
    out += digits[b >> 4];
    out += digits[b & 15];
  }
  return out;
}

std::vector<std::uint8_t> FromHex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}

// Runs the peer in `mode` with `input` on stdin; its stdout lines.
std::vector<std::string> RunPeer(const std::string& mode, const std::string& input) {
  const std::filesystem::path script = CBFNAV_NODE_PEER;
  if (!std::filesystem::exists(script.parent_path() / "node_modules" / "node-mavlink")) {
    ADD_FAILURE() << "node-mavlink is not installed in " << script.parent_path()
                  << ": run scripts/setup.sh (npm ci there)";
    return {};
  }
  const std::string stem = ::testing::TempDir() + "/mavlink_peer_" + std::to_string(getpid()) +
                           "_" + mode;
  std::ofstream(stem + ".in") << input;
  const std::string command = "node '" + script.string() + "' " + mode + " < '" + stem +
                              ".in' > '" + stem + ".out' 2> '" + stem + ".err'";
  const int status = std::system(command.c_str());
  std::ifstream out(stem + ".out"), err(stem + ".err");
  std::stringstream errors;
  errors << err.rdbuf();
  EXPECT_EQ(status, 0) << command << "\n" << errors.str();
  std::vector<std::string> lines;
  for (std::string line; std::getline(out, line);) lines.push_back(line);
  for (const char* ext : {".in", ".out", ".err"}) std::remove((stem + ext).c_str());
  return lines;
}

// Values that exercise every byte of every field: no zeros where a zero would hide a misplaced
// field, negative numbers, a 64-bit time above 2^32, and extension fields set.
std::vector<Message> Samples() {
  Heartbeat heartbeat{0x00060000u | (3u << 24), 2, 12, 129, 4, 3};
  AttitudeQuaternion attitude{123456, 0.70710677f, 0.01f, -0.02f, 0.70682f, 0.1f, -0.2f, 0.3f,
                              {0.5f, 0.5f, -0.5f, 0.5f}};
  LocalPositionNed position{654321, 1.5f, -2.25f, -1.75f, 0.125f, -0.5f, 0.0625f};
  CommandLong command;
  command.param = {1.0f, 6.0f, 0.0f, -4.0f, 5.5f, 6.25f, -7.125f};
  command.command = 176;
  command.target_system = 1;
  command.target_component = 1;
  command.confirmation = 2;
  CommandAck ack{400, 4, 50, -12345, 255, 191};
  SetAttitudeTarget setpoint;
  setpoint.time_boot_ms = 98765;
  setpoint.q = {0.9238795f, 0.01f, -0.02f, 0.3826834f};
  setpoint.body_roll_rate = 0.5f;
  setpoint.body_pitch_rate = -0.25f;
  setpoint.body_yaw_rate = 0.125f;
  setpoint.thrust = 0.5725f;
  setpoint.target_system = 1;
  setpoint.target_component = 1;
  setpoint.type_mask = 7;
  setpoint.thrust_body = {0.01f, -0.02f, -0.5725f};
  AttitudeTarget target;
  target.time_boot_ms = 4242;
  target.q = {0.5f, -0.5f, 0.5f, -0.5f};
  target.thrust = 0.25f;
  target.type_mask = 7;
  HighresImu imu;
  imu.time_usec = 5'000'000'123ull;
  imu.xacc = 0.1f;
  imu.yacc = -0.2f;
  imu.zacc = -9.81f;
  imu.xgyro = 0.01f;
  imu.ygyro = -0.02f;
  imu.zgyro = 0.03f;
  imu.xmag = 0.2f;
  imu.ymag = 0.0f;
  imu.zmag = 0.4f;
  imu.abs_pressure = 1013.25f;
  imu.diff_pressure = 0.5f;
  imu.pressure_alt = 12.5f;
  imu.temperature = 25.0f;
  imu.fields_updated = 0x1FFF;
  imu.id = 1;
  CameraTrigger trigger{7'000'000'001ull, 77};
  return {heartbeat, attitude, position, command, ack, setpoint, target, imu, trigger};
}

void ExpectSameFields(const json& ours, const json& theirs, std::string_view name) {
  for (const auto& [key, value] : ours.items()) {
    ASSERT_TRUE(theirs.contains(key)) << name << "." << key;
    const json& other = theirs[key];
    if (value.is_number_float()) {
      // Both sides hold float32: the decoded value must be the same float.
      EXPECT_EQ(static_cast<float>(other.get<double>()), value.get<float>()) << name << "." << key;
    } else if (value.is_array()) {
      ASSERT_EQ(other.size(), value.size()) << name << "." << key;
      for (std::size_t i = 0; i < value.size(); ++i) {
        EXPECT_EQ(static_cast<float>(other[i].get<double>()), value[i].get<float>())
            << name << "." << key << "[" << i << "]";
      }
    } else {
      EXPECT_EQ(other, value) << name << "." << key;
    }
  }
}

TEST(NodeMavlinkInterop, FramesWeEncodeDecodeThereWithTheSameValues) {
  Encoder encoder(1, 191);
  std::string input;
  const std::vector<Message> messages = Samples();
  for (const Message& m : messages) input += Hex(encoder.Encode(m).view()) + "\n";
  // A corrupt frame between them must be rejected there too.
  Encoder other(1, 191);
  Frame corrupt = other.Encode(messages[0]);
  corrupt.bytes[12] ^= 1;
  input += Hex(corrupt.view()) + "\n";
  const std::vector<std::string> lines = RunPeer("decode", input);
  ASSERT_EQ(lines.size(), messages.size());
  for (std::size_t i = 0; i < messages.size(); ++i) {
    const json decoded = json::parse(lines[i]);
    SCOPED_TRACE(lines[i]);
    EXPECT_EQ(decoded["name"], std::string(MessageName(messages[i])));
    EXPECT_EQ(decoded["msgid"], MessageId(messages[i]));
    EXPECT_EQ(decoded["sysid"], 1);
    EXPECT_EQ(decoded["compid"], 191);
    EXPECT_EQ(decoded["seq"], i);
    ExpectSameFields(Fields(messages[i]), decoded["fields"], MessageName(messages[i]));
  }
}

TEST(NodeMavlinkInterop, FramesItEncodesDecodeHereByteForByteTheSame) {
  const std::vector<Message> messages = Samples();
  std::string input;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    input += json{{"name", std::string(MessageName(messages[i]))},
                  {"sysid", 42},
                  {"compid", 1},
                  {"seq", i},
                  {"fields", Fields(messages[i])}}
                 .dump() +
             "\n";
  }
  const std::vector<std::string> lines = RunPeer("encode", input);
  ASSERT_EQ(lines.size(), messages.size());
  Encoder encoder(42, 1);
  Decoder decoder;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    SCOPED_TRACE(MessageName(messages[i]));
    const std::vector<std::uint8_t> theirs = FromHex(lines[i]);
    std::vector<Decoded> decoded;
    decoder.Feed(theirs, [&](const Decoded& d) { decoded.push_back(d); });
    ASSERT_EQ(decoded.size(), 1u) << lines[i];
    EXPECT_EQ(decoded[0].system_id, 42);
    EXPECT_EQ(decoded[0].sequence, i);
    EXPECT_EQ(ToString(decoded[0].message), ToString(messages[i]));
    // Same truncation, same field order, same checksum: the same bytes.
    EXPECT_EQ(lines[i], Hex(encoder.Encode(messages[i]).view()));
  }
  EXPECT_EQ(decoder.stats().errors(), 0);
}

}  // namespace
}  // namespace cbfnav::mavlink
