#pragma once

// A MAVLink v2 codec for the messages of messages.h: framing, CRC-16/MCRF4XX seeded with each
// message's CRC_EXTRA, payload zero-truncation, system and component ids, sequence numbers.
// Signing is not implemented (not needed on a companion computer's own link): frames are sent
// unsigned, and a signed frame received is counted as unsupported and skipped, as MAVLink asks
// of a receiver that does not understand an incompatibility flag. MAVLink v1 frames are skipped
// as bytes outside any frame.
// Bytes in, plain structs out and back; it knows nothing of missions or vehicles.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "cbfnav/mavlink/messages.h"

namespace cbfnav::mavlink {

inline constexpr std::uint8_t kMagicV2 = 0xFD;
inline constexpr std::uint8_t kMagicV1 = 0xFE;
inline constexpr std::size_t kHeaderLength = 10;    ///< magic .. msgid (3 bytes)
inline constexpr std::size_t kChecksumLength = 2;
inline constexpr std::size_t kSignatureLength = 13;
inline constexpr std::size_t kMaxPayloadLength = 255;
inline constexpr std::size_t kMaxFrameLength =
    kHeaderLength + kMaxPayloadLength + kChecksumLength + kSignatureLength;
inline constexpr std::uint8_t kIncompatSigned = 0x01;  ///< MAVLINK_IFLAG_SIGNED

/// CRC-16/MCRF4XX (MAVLink's X.25 checksum: polynomial 0x1021 reflected, initial 0xFFFF, no final
/// xor), accumulated over `bytes` from `crc`.
std::uint16_t Crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0xFFFF);
std::uint16_t Crc16(std::uint8_t byte, std::uint16_t crc);

/// One encoded frame.
struct Frame {
  std::array<std::uint8_t, kMaxFrameLength> bytes{};
  std::size_t size = 0;
  std::span<const std::uint8_t> view() const { return {bytes.data(), size}; }
};

/// What a message type looks like on the wire (from its Visit()).
struct MessageInfo {
  std::uint32_t id = 0;
  std::uint8_t crc_extra = 0;
  std::size_t base_length = 0;  ///< bytes of the base fields
  std::size_t max_length = 0;   ///< base and extension fields
  std::string_view name;
};

/// The info of a known message id, nullopt for an unknown one.
std::optional<MessageInfo> FindMessage(std::uint32_t id);

/// Encodes messages as unsigned MAVLink v2 frames from one system and component, numbering them
/// 0, 1, ..., 255, 0, ... Trailing zero bytes of the payload are cut (at least one stays).
class Encoder {
 public:
  Encoder(std::uint8_t system_id, std::uint8_t component_id)
      : system_id_(system_id), component_id_(component_id) {}

  Frame Encode(const Message& message);

  std::uint8_t system_id() const { return system_id_; }
  std::uint8_t component_id() const { return component_id_; }
  std::uint8_t next_sequence() const { return sequence_; }

 private:
  std::uint8_t system_id_;
  std::uint8_t component_id_;
  std::uint8_t sequence_ = 0;
};

/// One valid frame, decoded.
struct Decoded {
  std::uint8_t sequence = 0;
  std::uint8_t system_id = 0;
  std::uint8_t component_id = 0;
  std::size_t payload_length = 0;  ///< as received (after truncation)
  Message message;
};

/// What the decoder skipped, by reason.
struct DecoderStats {
  long frames = 0;         ///< valid frames decoded
  long bytes_skipped = 0;  ///< bytes outside any frame (garbage, the start of a broken frame)
  long crc_errors = 0;     ///< frames of a known id whose checksum failed
  long unknown_ids = 0;    ///< frames of a message id the codec does not know (skipped whole)
  long bad_lengths = 0;    ///< frames of a known id whose payload is longer than the message
  long unsupported = 0;    ///< signed frames, frames with unknown incompatibility flags
  long truncated = 0;      ///< frames cut short by the end of their datagram (Flush)

  long errors() const {
    return crc_errors + unknown_ids + bad_lengths + unsupported + truncated;
  }
};

/// A streaming MAVLink v2 parser: bytes in any chunks (a serial stream, UDP datagrams), valid
/// frames out. Bad input is counted in stats() and skipped, never thrown: after a failed
/// checksum the parser looks for the next start byte from the byte after the failed one, so one
/// corrupt or truncated frame costs no more than itself. No allocation.
class Decoder {
 public:
  /// Calls on_message(const Decoded&) for every valid frame completed by `bytes`.
  template <class OnMessage>
  void Feed(std::span<const std::uint8_t> bytes, OnMessage&& on_message) {
    for (const std::uint8_t byte : bytes) {
      Append(byte);
      while (Next(&decoded_)) on_message(static_cast<const Decoded&>(decoded_));
    }
  }

  /// The end of a datagram (or of a stream): the bytes of an unfinished frame are dropped and
  /// counted as truncated.
  void Flush();

  void ResetStats() { stats_ = {}; }
  const DecoderStats& stats() const { return stats_; }

 private:
  void Append(std::uint8_t byte);
  bool Next(Decoded* out);
  void Drop(std::size_t count);

  std::array<std::uint8_t, kMaxFrameLength> pending_{};
  std::size_t size_ = 0;
  Decoded decoded_;
  DecoderStats stats_;
};

/// A one-line description of a message, field by field ("COMMAND_LONG {param1: 1, ...}"), for
/// logs (the offboard app's --dry-run).
std::string ToString(const Message& message);

}  // namespace cbfnav::mavlink
