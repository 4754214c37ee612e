// The MAVLink v2 codec: the checksum, the CRC_EXTRA of each message derived from its field list,
// framing, truncation, ids, and bad input counted and skipped.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cbfnav/mavlink/codec.h"

namespace cbfnav::mavlink {
namespace {

std::vector<std::uint8_t> Bytes(const Frame& frame) {
  return {frame.bytes.begin(), frame.bytes.begin() + static_cast<long>(frame.size)};
}

std::vector<Decoded> DecodeAll(Decoder* decoder, const std::vector<std::uint8_t>& bytes) {
  std::vector<Decoded> out;
  decoder->Feed(bytes, [&](const Decoded& d) { out.push_back(d); });
  return out;
}

Heartbeat VehicleHeartbeat() {
  Heartbeat h;
  h.custom_mode = 6u << 16;
  h.type = 2;
  h.autopilot = 12;
  h.base_mode = 129;
  h.system_status = 4;
  return h;
}

TEST(Crc16, IsMcrf4xxOnItsCheckString) {
  // CRC-16/MCRF4XX's catalogue check value: "123456789" -> 0x6F91.
  const std::string check = "123456789";
  EXPECT_EQ(Crc16({reinterpret_cast<const std::uint8_t*>(check.data()), check.size()}), 0x6F91);
}

// CRC_EXTRA as MAVLink's generator derives it: the CRC of "NAME " and, for each base field in
// wire order, "type name " (and the array length as one byte), folded to 8 bits.
struct CrcExtraDeriver {
  std::uint16_t crc = 0xFFFF;
  void Add(const std::string& text) {
    for (const char c : text) crc = Crc16(static_cast<std::uint8_t>(c), crc);
  }
  template <class T>
  void operator()(FieldKind kind, const char* type, const char* name, const T& field) {
    if (kind != FieldKind::kBase) return;
    Add(std::string(type) + " ");
    Add(std::string(name) + " ");
    if constexpr (requires { field.size(); }) crc = Crc16(static_cast<std::uint8_t>(field.size()), crc);
  }
};

template <class T>
void ExpectCrcExtraFromFields() {
  CrcExtraDeriver deriver;
  deriver.Add(std::string(T::kName) + " ");
  T message;
  T::Visit(message, deriver);
  const auto extra = static_cast<std::uint8_t>((deriver.crc & 0xFF) ^ (deriver.crc >> 8));
  EXPECT_EQ(extra, T::kCrcExtra) << T::kName;
}

TEST(Messages, CrcExtraMatchesTheFieldListOfEachMessage) {
  // A field out of order, misnamed or of the wrong type would change the derived value.
  ExpectCrcExtraFromFields<Heartbeat>();
  ExpectCrcExtraFromFields<AttitudeQuaternion>();
  ExpectCrcExtraFromFields<LocalPositionNed>();
  ExpectCrcExtraFromFields<CommandLong>();
  ExpectCrcExtraFromFields<CommandAck>();
  ExpectCrcExtraFromFields<SetAttitudeTarget>();
  ExpectCrcExtraFromFields<AttitudeTarget>();
  ExpectCrcExtraFromFields<HighresImu>();
  ExpectCrcExtraFromFields<CameraTrigger>();
}

TEST(Messages, LengthsAreCommonXmls) {
  // Base and full payload lengths as common.xml's generated headers give them (*_MIN_LEN, *_LEN).
  const std::vector<std::tuple<std::uint32_t, std::size_t, std::size_t>> expected = {
      {0, 9, 9},    {31, 32, 48}, {32, 28, 28}, {76, 33, 33},  {77, 3, 10},
      {82, 39, 51}, {83, 37, 37}, {105, 62, 63}, {112, 12, 12}};
  for (const auto& [id, base, full] : expected) {
    const auto info = FindMessage(id);
    ASSERT_TRUE(info.has_value()) << id;
    EXPECT_EQ(info->base_length, base) << info->name;
    EXPECT_EQ(info->max_length, full) << info->name;
  }
  EXPECT_FALSE(FindMessage(1).has_value());  // SYS_STATUS: not spoken here
}

TEST(Encoder, WritesTheV2HeaderIdsAndSequence) {
  Encoder encoder(42, 191);
  const Frame first = encoder.Encode(VehicleHeartbeat());
  const Frame second = encoder.Encode(VehicleHeartbeat());
  // GIVEN a heartbeat whose last payload byte (mavlink_version 3) is not zero: no truncation.
  ASSERT_EQ(first.size, 10u + 9u + 2u);
  EXPECT_EQ(first.bytes[0], 0xFD);
  EXPECT_EQ(first.bytes[1], 9);     // len
  EXPECT_EQ(first.bytes[2], 0);     // incompat: unsigned
  EXPECT_EQ(first.bytes[4], 0);     // seq
  EXPECT_EQ(second.bytes[4], 1);
  EXPECT_EQ(first.bytes[5], 42);    // sysid
  EXPECT_EQ(first.bytes[6], 191);   // compid
  EXPECT_EQ(first.bytes[7], 0);     // msgid 0, 3 bytes
  // custom_mode first (the largest field), little-endian: 6 << 16 = 00 00 06 00.
  EXPECT_EQ(first.bytes[10], 0x00);
  EXPECT_EQ(first.bytes[12], 0x06);
  EXPECT_EQ(first.bytes[14], 2);    // type
  EXPECT_EQ(first.bytes[15], 12);   // autopilot
}

TEST(Encoder, SequenceWrapsAfter255) {
  Encoder encoder(1, 1);
  for (int i = 0; i < 256; ++i) encoder.Encode(CameraTrigger{});
  EXPECT_EQ(encoder.Encode(CameraTrigger{}).bytes[4], 0);
}

TEST(Encoder, TruncatesTrailingZerosAndTheDecoderRestoresThem) {
  Encoder encoder(1, 1);
  CommandAck ack;
  ack.command = 400;  // 0x0190
  ack.result = 0;     // everything after command is zero
  const Frame frame = encoder.Encode(ack);
  EXPECT_EQ(frame.bytes[1], 2);  // only command's two bytes survive
  CommandAck all_zero;
  EXPECT_EQ(encoder.Encode(all_zero).bytes[1], 1);  // the first byte always stays
  Decoder decoder;
  const auto decoded = DecodeAll(&decoder, Bytes(frame));
  ASSERT_EQ(decoded.size(), 1u);
  const auto& back = std::get<CommandAck>(decoded[0].message);
  EXPECT_EQ(back.command, 400);
  EXPECT_EQ(back.result, 0);
  EXPECT_EQ(back.result_param2, 0);
  EXPECT_EQ(decoded[0].payload_length, 2u);
}

TEST(Decoder, RoundTripsEveryMessageWithItsIds) {
  Encoder encoder(7, 9);
  SetAttitudeTarget setpoint;
  setpoint.time_boot_ms = 123456;
  setpoint.q = {0.9238795f, 0.0f, 0.0f, 0.3826834f};
  setpoint.thrust = 0.57f;
  setpoint.type_mask = 7;
  setpoint.target_system = 1;
  setpoint.target_component = 1;
  setpoint.thrust_body = {0.0f, 0.0f, -0.57f};
  HighresImu imu;
  imu.time_usec = 0x0102030405060708ull;
  imu.zacc = -9.81f;
  imu.xgyro = 0.01f;
  imu.fields_updated = 0x3F;
  imu.id = 2;
  CommandLong command;
  command.command = 176;
  command.param = {1, 6, 0, 0, 0, 0, -1.5f};
  const std::vector<Message> messages = {VehicleHeartbeat(), setpoint, imu, command,
                                         AttitudeQuaternion{}, LocalPositionNed{},
                                         AttitudeTarget{}, CommandAck{}, CameraTrigger{3, 4}};
  std::vector<std::uint8_t> stream;
  for (const Message& m : messages) {
    const auto bytes = Bytes(encoder.Encode(m));
    stream.insert(stream.end(), bytes.begin(), bytes.end());
  }
  Decoder decoder;
  const auto decoded = DecodeAll(&decoder, stream);
  ASSERT_EQ(decoded.size(), messages.size());
  for (std::size_t i = 0; i < messages.size(); ++i) {
    EXPECT_EQ(decoded[i].system_id, 7);
    EXPECT_EQ(decoded[i].component_id, 9);
    EXPECT_EQ(decoded[i].sequence, i);
    EXPECT_EQ(ToString(decoded[i].message), ToString(messages[i]));
  }
  const auto& s = std::get<SetAttitudeTarget>(decoded[1].message);
  EXPECT_EQ(s.time_boot_ms, 123456u);
  EXPECT_FLOAT_EQ(s.q[3], 0.3826834f);
  EXPECT_FLOAT_EQ(s.thrust_body[2], -0.57f);
  EXPECT_EQ(std::get<HighresImu>(decoded[2].message).time_usec, 0x0102030405060708ull);
  EXPECT_EQ(std::get<HighresImu>(decoded[2].message).id, 2);
  EXPECT_EQ(decoder.stats().frames, static_cast<long>(messages.size()));
  EXPECT_EQ(decoder.stats().errors(), 0);
}

TEST(Decoder, FramesSplitAcrossChunksDecodeOnce) {
  Encoder encoder(1, 1);
  const auto bytes = Bytes(encoder.Encode(VehicleHeartbeat()));
  Decoder decoder;
  int count = 0;
  for (const std::uint8_t b : bytes) {
    decoder.Feed(std::span<const std::uint8_t>(&b, 1), [&](const Decoded&) { ++count; });
  }
  EXPECT_EQ(count, 1);
}

TEST(Decoder, GarbageIsSkippedAndTheNextFrameFound) {
  Encoder encoder(1, 1);
  std::vector<std::uint8_t> stream = {0x00, 0x12, 0xFE, 0x33, 0xFD};  // 0xFD: a false start
  const auto frame = Bytes(encoder.Encode(VehicleHeartbeat()));
  stream.insert(stream.end(), frame.begin(), frame.end());
  Decoder decoder;
  EXPECT_EQ(DecodeAll(&decoder, stream).size(), 1u);
  EXPECT_GE(decoder.stats().bytes_skipped, 4);
}

TEST(Decoder, AWrongChecksumIsCountedAndTheFollowingFrameStillDecodes) {
  Encoder encoder(1, 1);
  auto bad = Bytes(encoder.Encode(VehicleHeartbeat()));
  bad[12] ^= 0x40;  // a bit flip in the payload
  const auto good = Bytes(encoder.Encode(VehicleHeartbeat()));
  bad.insert(bad.end(), good.begin(), good.end());
  Decoder decoder;
  const auto decoded = DecodeAll(&decoder, bad);
  ASSERT_EQ(decoded.size(), 1u);
  EXPECT_EQ(decoded[0].sequence, 1);
  EXPECT_EQ(decoder.stats().crc_errors, 1);
}

TEST(Decoder, ATruncatedFrameCostsOnlyItself) {
  Encoder encoder(1, 1);
  auto cut = Bytes(encoder.Encode(SetAttitudeTarget{}));
  cut.resize(cut.size() - 5);  // the sender died mid-frame
  const auto good = Bytes(encoder.Encode(VehicleHeartbeat()));
  std::vector<std::uint8_t> stream = cut;
  stream.insert(stream.end(), good.begin(), good.end());
  Decoder decoder;
  const auto decoded = DecodeAll(&decoder, stream);
  ASSERT_EQ(decoded.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<Heartbeat>(decoded[0].message));
  EXPECT_GE(decoder.stats().crc_errors, 1);
  // In a datagram, the end of the datagram ends the frame.
  Decoder datagram;
  EXPECT_TRUE(DecodeAll(&datagram, cut).empty());
  datagram.Flush();
  EXPECT_EQ(datagram.stats().truncated, 1);
}

TEST(Decoder, UnknownIdsAreSkippedWhole) {
  // A SYS_STATUS-like frame (#1) this codec does not know, then a heartbeat.
  std::vector<std::uint8_t> stream = {0xFD, 4, 0, 0, 0, 1, 1, 1, 0, 0, 0xFD, 0xFD, 0xFD, 0xFD,
                                      0xAA, 0xBB};
  Encoder encoder(1, 1);
  const auto good = Bytes(encoder.Encode(VehicleHeartbeat()));
  stream.insert(stream.end(), good.begin(), good.end());
  Decoder decoder;
  EXPECT_EQ(DecodeAll(&decoder, stream).size(), 1u);
  EXPECT_EQ(decoder.stats().unknown_ids, 1);
  EXPECT_EQ(decoder.stats().crc_errors, 0);  // its 0xFD payload bytes were not rescanned
}

// A frame of a known id with a valid checksum but a payload longer than the message.
std::vector<std::uint8_t> OverlongHeartbeat() {
  std::vector<std::uint8_t> frame = {0xFD, 12, 0, 0, 0, 1, 1, 0, 0, 0};
  for (int i = 0; i < 12; ++i) frame.push_back(static_cast<std::uint8_t>(i + 1));
  std::uint16_t crc = Crc16(std::span<const std::uint8_t>(frame.data() + 1, frame.size() - 1));
  crc = Crc16(Heartbeat::kCrcExtra, crc);
  frame.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  frame.push_back(static_cast<std::uint8_t>(crc >> 8));
  return frame;
}

TEST(Decoder, APayloadLongerThanTheMessageIsAWrongLength) {
  Decoder decoder;
  EXPECT_TRUE(DecodeAll(&decoder, OverlongHeartbeat()).empty());
  EXPECT_EQ(decoder.stats().bad_lengths, 1);
}

TEST(Decoder, SignedFramesAndUnknownFlagsAreUnsupported) {
  Encoder encoder(1, 1);
  auto frame = Bytes(encoder.Encode(VehicleHeartbeat()));
  auto flagged = frame;
  flagged[2] = 0x02;  // an incompatibility flag nobody defined
  Decoder decoder;
  EXPECT_TRUE(DecodeAll(&decoder, flagged).empty());
  EXPECT_EQ(decoder.stats().unsupported, 1);
  // Signed: the flag is part of the checksummed header, then 13 signature bytes follow.
  auto signed_frame = frame;
  signed_frame[2] = kIncompatSigned;
  const std::size_t len = signed_frame[1];
  std::uint16_t crc = Crc16(std::span<const std::uint8_t>(signed_frame.data() + 1, 9 + len));
  crc = Crc16(Heartbeat::kCrcExtra, crc);
  signed_frame[10 + len] = static_cast<std::uint8_t>(crc & 0xFF);
  signed_frame[11 + len] = static_cast<std::uint8_t>(crc >> 8);
  signed_frame.insert(signed_frame.end(), 13, 0x5A);
  Decoder signed_decoder;
  EXPECT_TRUE(DecodeAll(&signed_decoder, signed_frame).empty());
  EXPECT_EQ(signed_decoder.stats().unsupported, 1);
}

TEST(Decoder, RandomBytesNeverCrashAndValidFramesAmongThemSurvive) {
  // Property: 2000 valid frames interleaved with random garbage (fixed seed) all decode, in order,
  // unless the garbage right before a frame started a frame that swallowed it.
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> byte(0, 255), count(0, 40);
  Encoder encoder(1, 1);
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 2000; ++i) {
    for (int g = count(rng); g > 0; --g) stream.push_back(static_cast<std::uint8_t>(byte(rng)));
    CameraTrigger trigger;
    trigger.seq = static_cast<std::uint32_t>(i + 1);
    const auto frame = Bytes(encoder.Encode(trigger));
    stream.insert(stream.end(), frame.begin(), frame.end());
  }
  Decoder decoder;
  std::uint32_t last = 0;
  int decoded = 0;
  decoder.Feed(stream, [&](const Decoded& d) {
    const auto* t = std::get_if<CameraTrigger>(&d.message);
    if (t == nullptr || t->seq == 0) return;  // a garbage frame that happened to check out
    EXPECT_GT(t->seq, last);
    last = t->seq;
    ++decoded;
  });
  EXPECT_GE(decoded, 1980);  // at most ~1% lost to garbage that looked like a frame start
  EXPECT_GT(decoder.stats().bytes_skipped, 30000);
}

TEST(ToString, NamesEveryField) {
  EXPECT_EQ(ToString(CameraTrigger{17, 3}), "CAMERA_TRIGGER {time_usec: 17, seq: 3}");
}

}  // namespace
}  // namespace cbfnav::mavlink
