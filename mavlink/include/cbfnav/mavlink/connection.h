#pragma once

#include <array>
#include <memory>

#include "cbfnav/mavlink/codec.h"
#include "cbfnav/mavlink/link.h"

namespace cbfnav::mavlink {

/// A link with its codec: messages out as this system and component, messages in as decoded
/// frames. Never throws once constructed.
class Connection {
 public:
  Connection(std::unique_ptr<Link> link, std::uint8_t system_id, std::uint8_t component_id)
      : link_(std::move(link)), encoder_(system_id, component_id) {}

  /// Encodes and sends; false when the link could not send it.
  bool Send(const Message& message) {
    const Frame frame = encoder_.Encode(message);
    const bool sent = link_->Send(frame.view());
    sent ? ++sent_ : ++send_failures_;
    return sent;
  }

  /// Waits at most timeout_s for input, then decodes all that came (without waiting again);
  /// calls on_message(const Decoded&) per valid frame. Returns the frames decoded.
  template <class OnMessage>
  int Poll(double timeout_s, OnMessage&& on_message) {
    int frames = 0;
    for (double wait = timeout_s;; wait = 0.0) {
      const std::size_t n = link_->Receive(buffer_, wait);
      if (n == 0) break;
      decoder_.Feed(std::span<const std::uint8_t>(buffer_.data(), n), [&](const Decoded& d) {
        ++frames;
        on_message(d);
      });
      if (link_->datagrams()) decoder_.Flush();
    }
    return frames;
  }

  Link& link() { return *link_; }
  const DecoderStats& stats() const { return decoder_.stats(); }
  long sent() const { return sent_; }
  long send_failures() const { return send_failures_; }

 private:
  std::unique_ptr<Link> link_;
  Encoder encoder_;
  Decoder decoder_;
  std::array<std::uint8_t, 65536> buffer_{};
  long sent_ = 0;
  long send_failures_ = 0;
};

}  // namespace cbfnav::mavlink
