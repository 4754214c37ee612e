#include "cbfnav/mavlink/link.h"

#include <arpa/inet.h>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdexcept>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

namespace cbfnav::mavlink {
namespace {

static_assert(sizeof(sockaddr_in) <= 16);

std::string Errno() { return std::strerror(errno); }

sockaddr_in ToSockaddr(const UdpLink::Address& address) {
  sockaddr_in out{};
  out.sin_family = AF_INET;
  out.sin_port = htons(address.port);
  const std::string host = address.host.empty() ? "0.0.0.0" : address.host;
  const std::string numeric = host == "localhost" ? "127.0.0.1" : host;
  if (inet_pton(AF_INET, numeric.c_str(), &out.sin_addr) != 1) {
    throw std::invalid_argument("'" + host + "' is not an IPv4 address");
  }
  return out;
}

std::string ToText(const sockaddr_in& address) {
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &address.sin_addr, text, sizeof(text));
  return std::string(text) + ":" + std::to_string(ntohs(address.sin_port));
}

// Waits for input on fd at most timeout_s; true when there is some.
bool WaitReadable(int fd, double timeout_s) {
  pollfd p{fd, POLLIN, 0};
  const int timeout_ms =
      std::isfinite(timeout_s) && timeout_s > 0.0 ? static_cast<int>(std::ceil(timeout_s * 1e3)) : 0;
  return poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN) != 0;
}

speed_t BaudConstant(int baud) {
  switch (baud) {
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 3000000: return B3000000;
    default:
      throw std::invalid_argument("serial baud rate " + std::to_string(baud) +
                                  " is not one of 57600, 115200, 230400, 460800, 500000, 921600, "
                                  "1000000, 1500000, 2000000, 3000000");
  }
}

long ParseNumber(const std::string& text, const std::string& address, const char* what,
                 long max) {
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || value < 0 || value > max) {
    throw std::invalid_argument("link address '" + address + "': " + what + " '" + text +
                                "' is not a number in [0, " + std::to_string(max) + "]");
  }
  return value;
}

std::uint16_t ParsePort(const std::string& text, const std::string& address) {
  return static_cast<std::uint16_t>(ParseNumber(text, address, "port", 65535));
}

}  // namespace

UdpLink::UdpLink(const Address& bind, std::optional<Address> remote) {
  const sockaddr_in local = ToSockaddr(bind);
  bind_text_ = ToText(local);
  if (remote) {
    const sockaddr_in peer = ToSockaddr(*remote);
    std::memcpy(peer_, &peer, sizeof(peer));
    fixed_remote_ = has_peer_ = true;
  }
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error("udp: cannot create a socket: " + Errno());
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) != 0) {
    const std::string why = Errno();
    close(fd_);
    throw std::runtime_error("udp: cannot bind " + bind_text_ + ": " + why);
  }
  sockaddr_in bound{};
  socklen_t size = sizeof(bound);
  getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &size);
  local_port_ = ntohs(bound.sin_port);
}

UdpLink::~UdpLink() {
  if (fd_ >= 0) close(fd_);
}

bool UdpLink::Send(std::span<const std::uint8_t> bytes) {
  if (!has_peer_) return false;
  const ssize_t sent = sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT,
                              reinterpret_cast<const sockaddr*>(peer_), sizeof(sockaddr_in));
  return sent == static_cast<ssize_t>(bytes.size());
}

std::size_t UdpLink::Receive(std::span<std::uint8_t> buffer, double timeout_s) {
  if (!WaitReadable(fd_, timeout_s)) return 0;
  sockaddr_in from{};
  socklen_t size = sizeof(from);
  const ssize_t n = recvfrom(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT,
                             reinterpret_cast<sockaddr*>(&from), &size);
  if (n <= 0) return 0;  // includes ECONNREFUSED from a closed peer port: nothing came
  if (!fixed_remote_) {
    std::memcpy(peer_, &from, sizeof(from));
    has_peer_ = true;
  }
  return static_cast<std::size_t>(n);
}

std::string UdpLink::Describe() const {
  std::string text = "udp " + bind_text_.substr(0, bind_text_.rfind(':')) + ":" +
                     std::to_string(local_port_);
  if (has_peer_) {
    sockaddr_in peer;
    std::memcpy(&peer, peer_, sizeof(peer));
    text += (fixed_remote_ ? " -> " : " <-> ") + ToText(peer);
  }
  return text;
}

SerialLink::SerialLink(const std::string& path, int baud) : path_(path), baud_(baud) {
  const speed_t speed = BaudConstant(baud);
  fd_ = open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error("serial: cannot open " + path + ": " + Errno());
  termios tio{};
  if (tcgetattr(fd_, &tio) != 0) {
    const std::string why = Errno();
    close(fd_);
    throw std::runtime_error("serial: " + path + " is not a terminal device: " + why);
  }
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~CRTSCTS;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  cfsetispeed(&tio, speed);
  cfsetospeed(&tio, speed);
  if (tcsetattr(fd_, TCSANOW, &tio) != 0) {
    const std::string why = Errno();
    close(fd_);
    throw std::runtime_error("serial: cannot configure " + path + ": " + why);
  }
}

SerialLink::~SerialLink() {
  if (fd_ >= 0) close(fd_);
}

bool SerialLink::Send(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  for (int attempts = 0; done < bytes.size() && attempts < 100; ++attempts) {
    const ssize_t n = write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno != EAGAIN && errno != EINTR) {
      return false;
    } else {
      pollfd p{fd_, POLLOUT, 0};
      poll(&p, 1, 1);
    }
  }
  return done == bytes.size();
}

std::size_t SerialLink::Receive(std::span<std::uint8_t> buffer, double timeout_s) {
  if (!WaitReadable(fd_, timeout_s)) return 0;
  const ssize_t n = read(fd_, buffer.data(), buffer.size());
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

std::string SerialLink::Describe() const {
  return "serial " + path_ + " at " + std::to_string(baud_) + " baud";
}

std::unique_ptr<Link> OpenLink(const std::string& address) {
  const auto starts = [&](const char* prefix) { return address.rfind(prefix, 0) == 0; };
  const auto host_port = [&](const std::string& rest) {
    const std::size_t colon = rest.rfind(':');
    if (colon == std::string::npos) {
      throw std::invalid_argument("link address '" + address + "' has no :PORT");
    }
    return UdpLink::Address{rest.substr(0, colon), ParsePort(rest.substr(colon + 1), address)};
  };
  try {
    if (starts("udp://")) {
      return std::make_unique<UdpLink>(host_port(address.substr(6)), std::nullopt);
    }
    if (starts("udpout://")) {
      std::string rest = address.substr(9);
      UdpLink::Address bind{"0.0.0.0", 0};
      if (const std::size_t q = rest.find("?bind="); q != std::string::npos) {
        bind.port = ParsePort(rest.substr(q + 6), address);
        rest = rest.substr(0, q);
      }
      return std::make_unique<UdpLink>(bind, host_port(rest));
    }
    if (starts("serial://")) {
      std::string path = address.substr(9);
      int baud = 921600;
      if (const std::size_t colon = path.rfind(':'); colon != std::string::npos) {
        baud = static_cast<int>(ParseNumber(path.substr(colon + 1), address, "baud", 1 << 30));
        path = path.substr(0, colon);
      }
      if (path.empty()) throw std::invalid_argument("link address '" + address + "' has no device");
      return std::make_unique<SerialLink>(path, baud);
    }
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind("link address", 0) == 0) throw;
    throw std::invalid_argument("link address '" + address + "': " + what);
  }
  throw std::invalid_argument("link address '" + address +
                              "': expected udp://[HOST]:PORT, udpout://HOST:PORT[?bind=PORT] or "
                              "serial://PATH[:BAUD]");
}

}  // namespace cbfnav::mavlink
