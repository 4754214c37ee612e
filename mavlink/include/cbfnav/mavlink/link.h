#pragma once

// Byte transports for MAVLink at the edge: UDP (PX4's offboard API port, a SITL on loopback) and
// a serial port (a flight controller's TELEM port). They move bytes; the codec frames them.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

namespace cbfnav::mavlink {

/// A bidirectional byte link. Send and Receive never throw; a link that cannot be opened throws
/// std::runtime_error from its constructor, naming the address and the system's reason.
class Link {
 public:
  virtual ~Link() = default;

  /// Sends bytes (one frame, one datagram); false when nothing could be sent (no peer known yet,
  /// the peer's port closed, a full serial buffer).
  virtual bool Send(std::span<const std::uint8_t> bytes) = 0;

  /// Waits at most timeout_s for input and reads what is there (one datagram for UDP) into
  /// `buffer`; returns the byte count, 0 when nothing came.
  virtual std::size_t Receive(std::span<std::uint8_t> buffer, double timeout_s) = 0;

  /// Whether each Receive() is one whole datagram (a frame never spans two).
  virtual bool datagrams() const = 0;

  /// The address, for logs ("udp://0.0.0.0:14540 <- 127.0.0.1:14580").
  virtual std::string Describe() const = 0;
};

/// UDP on IPv4. Binds `bind_host:bind_port` (port 0: any free port) and sends to `remote`; without
/// a remote it answers whoever sent the latest datagram, as PX4's offboard API partner listens on
/// 14540 for the autopilot's stream.
class UdpLink final : public Link {
 public:
  struct Address {
    std::string host;
    std::uint16_t port = 0;
  };

  UdpLink(const Address& bind, std::optional<Address> remote);
  ~UdpLink() override;
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;

  bool Send(std::span<const std::uint8_t> bytes) override;
  std::size_t Receive(std::span<std::uint8_t> buffer, double timeout_s) override;
  bool datagrams() const override { return true; }
  std::string Describe() const override;

  /// The port actually bound (useful with port 0).
  std::uint16_t local_port() const { return local_port_; }
  bool has_peer() const { return has_peer_; }

 private:
  int fd_ = -1;
  std::uint16_t local_port_ = 0;
  bool fixed_remote_ = false;
  bool has_peer_ = false;
  unsigned char peer_[16] = {};  // sockaddr_in
  std::string bind_text_;
};

/// A serial port in raw 8N1 mode at a standard baud rate (57600 .. 3000000).
class SerialLink final : public Link {
 public:
  SerialLink(const std::string& path, int baud);
  ~SerialLink() override;
  SerialLink(const SerialLink&) = delete;
  SerialLink& operator=(const SerialLink&) = delete;

  bool Send(std::span<const std::uint8_t> bytes) override;
  std::size_t Receive(std::span<std::uint8_t> buffer, double timeout_s) override;
  bool datagrams() const override { return false; }
  std::string Describe() const override;

 private:
  int fd_ = -1;
  std::string path_;
  int baud_ = 0;
};

/// Opens a link from a MAVSDK-style address:
///   udp://[HOST]:PORT            listen on HOST:PORT (default host 0.0.0.0), answer the sender
///   udpout://HOST:PORT[?bind=P]  send to HOST:PORT from local port P (default: any)
///   serial://PATH[:BAUD]         a serial device (default 921600 baud)
/// Throws std::invalid_argument for an address that does not parse (naming it and the forms
/// above) and std::runtime_error when the socket or device cannot be opened.
std::unique_ptr<Link> OpenLink(const std::string& address);

}  // namespace cbfnav::mavlink
