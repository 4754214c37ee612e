#include "cbfnav/mavlink/codec.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <sstream>
#include <type_traits>
#include <utility>

namespace cbfnav::mavlink {
namespace {

template <class T>
struct IsStdArray : std::false_type {};
template <class T, std::size_t N>
struct IsStdArray<std::array<T, N>> : std::true_type {};

template <class T>
constexpr std::size_t FieldSize(const T& field) {
  if constexpr (IsStdArray<T>::value) {
    return field.size() * sizeof(typename T::value_type);
  } else {
    return sizeof(T);
  }
}

// Little-endian scalars, whatever the host's byte order.
template <class T>
void PutScalar(T value, std::uint8_t* out) {
  using U = std::conditional_t<sizeof(T) == 1, std::uint8_t,
            std::conditional_t<sizeof(T) == 2, std::uint16_t,
            std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  const U bits = std::bit_cast<U>(value);
  for (std::size_t i = 0; i < sizeof(T); ++i) out[i] = static_cast<std::uint8_t>(bits >> (8 * i));
}

template <class T>
T GetScalar(const std::uint8_t* in) {
  using U = std::conditional_t<sizeof(T) == 1, std::uint8_t,
            std::conditional_t<sizeof(T) == 2, std::uint16_t,
            std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  U bits = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) bits |= static_cast<U>(U{in[i]} << (8 * i));
  return std::bit_cast<T>(bits);
}

struct Sizer {
  std::size_t base = 0;
  std::size_t total = 0;
  template <class T>
  void operator()(FieldKind kind, const char*, const char*, const T& field) {
    total += FieldSize(field);
    if (kind == FieldKind::kBase) base += FieldSize(field);
  }
};

struct Writer {
  std::uint8_t* out;
  std::size_t offset = 0;
  template <class T>
  void operator()(FieldKind, const char*, const char*, const T& field) {
    if constexpr (IsStdArray<T>::value) {
      for (const auto& element : field) {
        PutScalar(element, out + offset);
        offset += sizeof(element);
      }
    } else {
      PutScalar(field, out + offset);
      offset += sizeof(T);
    }
  }
};

struct Reader {
  const std::uint8_t* in;
  std::size_t offset = 0;
  template <class T>
  void operator()(FieldKind, const char*, const char*, T& field) {
    if constexpr (IsStdArray<T>::value) {
      for (auto& element : field) {
        element = GetScalar<typename T::value_type>(in + offset);
        offset += sizeof(element);
      }
    } else {
      field = GetScalar<T>(in + offset);
      offset += sizeof(T);
    }
  }
};

struct Printer {
  std::ostringstream* out;
  bool first = true;
  template <class T>
  static void PrintScalar(std::ostringstream* out, T value) {
    if constexpr (sizeof(T) == 1) {
      *out << static_cast<int>(value);
    } else {
      *out << value;
    }
  }
  template <class T>
  void operator()(FieldKind, const char*, const char* name, const T& field) {
    *out << (first ? "" : ", ") << name << ": ";
    first = false;
    if constexpr (IsStdArray<T>::value) {
      *out << '[';
      for (std::size_t i = 0; i < field.size(); ++i) {
        if (i > 0) *out << ", ";
        PrintScalar(out, field[i]);
      }
      *out << ']';
    } else {
      PrintScalar(out, field);
    }
  }
};

template <class T>
MessageInfo InfoOf() {
  T message;
  Sizer sizer;
  T::Visit(message, sizer);
  return {T::kId, T::kCrcExtra, sizer.base, sizer.total, T::kName};
}

template <class T>
Message DecodeAs(const std::uint8_t* payload) {
  T message;
  T::Visit(message, Reader{payload});
  return message;
}

using DecodeFunction = Message (*)(const std::uint8_t*);

struct Entry {
  MessageInfo info;
  DecodeFunction decode;
};

template <std::size_t... I>
std::array<Entry, sizeof...(I)> MakeTable(std::index_sequence<I...>) {
  return {Entry{InfoOf<std::variant_alternative_t<I, Message>>(),
                &DecodeAs<std::variant_alternative_t<I, Message>>}...};
}

const auto& Table() {
  static const auto table = MakeTable(std::make_index_sequence<std::variant_size_v<Message>>());
  return table;
}

const Entry* FindEntry(std::uint32_t id) {
  for (const Entry& entry : Table()) {
    if (entry.info.id == id) return &entry;
  }
  return nullptr;
}

}  // namespace

std::uint16_t Crc16(std::uint8_t byte, std::uint16_t crc) {
  std::uint8_t tmp = byte ^ static_cast<std::uint8_t>(crc & 0xFF);
  tmp ^= static_cast<std::uint8_t>(tmp << 4);
  return static_cast<std::uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
}

std::uint16_t Crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (const std::uint8_t byte : bytes) crc = Crc16(byte, crc);
  return crc;
}

std::optional<MessageInfo> FindMessage(std::uint32_t id) {
  const Entry* entry = FindEntry(id);
  if (entry == nullptr) return std::nullopt;
  return entry->info;
}

std::uint32_t MessageId(const Message& message) {
  return std::visit([](const auto& m) { return std::decay_t<decltype(m)>::kId; }, message);
}

std::string_view MessageName(const Message& message) {
  return std::visit([](const auto& m) { return std::decay_t<decltype(m)>::kName; }, message);
}

Frame Encoder::Encode(const Message& message) {
  Frame frame;
  std::uint8_t* const b = frame.bytes.data();
  std::uint8_t crc_extra = 0;
  std::size_t length = std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        Writer writer{b + kHeaderLength};
        T::Visit(m, writer);
        crc_extra = T::kCrcExtra;
        return writer.offset;
      },
      message);
  // MAVLink 2 truncation: trailing zero bytes are not sent (the receiver zero-fills them); the
  // first byte always stays.
  while (length > 1 && b[kHeaderLength + length - 1] == 0) --length;
  const std::uint32_t id = MessageId(message);
  b[0] = kMagicV2;
  b[1] = static_cast<std::uint8_t>(length);
  b[2] = 0;  // incompat_flags: unsigned
  b[3] = 0;  // compat_flags
  b[4] = sequence_++;
  b[5] = system_id_;
  b[6] = component_id_;
  b[7] = static_cast<std::uint8_t>(id & 0xFF);
  b[8] = static_cast<std::uint8_t>((id >> 8) & 0xFF);
  b[9] = static_cast<std::uint8_t>((id >> 16) & 0xFF);
  std::uint16_t crc = Crc16(std::span<const std::uint8_t>(b + 1, kHeaderLength - 1 + length));
  crc = Crc16(crc_extra, crc);
  b[kHeaderLength + length] = static_cast<std::uint8_t>(crc & 0xFF);
  b[kHeaderLength + length + 1] = static_cast<std::uint8_t>(crc >> 8);
  frame.size = kHeaderLength + length + kChecksumLength;
  return frame;
}

void Decoder::Append(std::uint8_t byte) {
  if (size_ == pending_.size()) Drop(1);  // cannot happen: Next() consumes a full buffer
  pending_[size_++] = byte;
}

void Decoder::Drop(std::size_t count) {
  count = std::min(count, size_);
  std::memmove(pending_.data(), pending_.data() + count, size_ - count);
  size_ -= count;
}

void Decoder::Flush() {
  if (size_ > 0) {
    if (pending_[0] == kMagicV2) {
      ++stats_.truncated;
    } else {
      stats_.bytes_skipped += static_cast<long>(size_);
    }
  }
  size_ = 0;
}

bool Decoder::Next(Decoded* out) {
  while (size_ > 0) {
    const std::uint8_t* const b = pending_.data();
    if (b[0] != kMagicV2) {
      // Garbage, or a MAVLink v1 frame (0xFE), which this codec does not speak: skipped byte by
      // byte, so that a v2 frame right behind it is found.
      ++stats_.bytes_skipped;
      Drop(1);
      continue;
    }
    if (size_ < kHeaderLength) return false;
    const std::size_t length = b[1];
    const std::uint8_t incompat = b[2];
    if ((incompat & ~kIncompatSigned) != 0) {
      ++stats_.unsupported;  // a flag this codec cannot honour: the frame's extent is unknown
      Drop(1);
      continue;
    }
    const bool is_signed = (incompat & kIncompatSigned) != 0;
    const std::size_t total =
        kHeaderLength + length + kChecksumLength + (is_signed ? kSignatureLength : 0);
    if (size_ < total) return false;
    const std::uint32_t id = std::uint32_t{b[7]} | (std::uint32_t{b[8]} << 8) |
                             (std::uint32_t{b[9]} << 16);
    const Entry* entry = FindEntry(id);
    if (entry == nullptr) {
      ++stats_.unknown_ids;  // no CRC_EXTRA to check it with: skipped as the header says
      Drop(total);
      continue;
    }
    std::uint16_t crc = Crc16(std::span<const std::uint8_t>(b + 1, kHeaderLength - 1 + length));
    crc = Crc16(entry->info.crc_extra, crc);
    const std::uint16_t received = static_cast<std::uint16_t>(
        b[kHeaderLength + length] | (b[kHeaderLength + length + 1] << 8));
    if (crc != received) {
      ++stats_.crc_errors;
      ++stats_.bytes_skipped;
      Drop(1);  // look for a start byte inside what was taken for this frame
      continue;
    }
    if (is_signed) {
      ++stats_.unsupported;
      Drop(total);
      continue;
    }
    if (length > entry->info.max_length) {
      ++stats_.bad_lengths;
      Drop(total);
      continue;
    }
    std::array<std::uint8_t, kMaxPayloadLength> payload{};
    std::memcpy(payload.data(), b + kHeaderLength, length);
    out->sequence = b[4];
    out->system_id = b[5];
    out->component_id = b[6];
    out->payload_length = length;
    out->message = entry->decode(payload.data());
    ++stats_.frames;
    Drop(total);
    return true;
  }
  return false;
}

std::string ToString(const Message& message) {
  std::ostringstream out;
  out.precision(7);
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        out << T::kName << " {";
        T::Visit(m, Printer{&out});
        out << '}';
      },
      message);
  return out.str();
}

}  // namespace cbfnav::mavlink
