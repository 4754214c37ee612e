// The links on this machine: UDP on loopback both ways, and a serial port played by a pty pair.

#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "cbfnav/mavlink/codec.h"
#include "cbfnav/mavlink/link.h"

namespace cbfnav::mavlink {
namespace {

TEST(UdpLink, AListenerAnswersWhoeverSpokeToIt) {
  // GIVEN a listener on a free port (as the offboard app on 14540) and a vehicle sending to it.
  UdpLink listener({"127.0.0.1", 0}, std::nullopt);
  EXPECT_FALSE(listener.Send(std::vector<std::uint8_t>{1}));  // nobody to answer yet
  UdpLink vehicle({"127.0.0.1", 0}, UdpLink::Address{"127.0.0.1", listener.local_port()});
  Encoder encoder(1, 1);
  const Frame frame = encoder.Encode(Heartbeat{});
  ASSERT_TRUE(vehicle.Send(frame.view()));
  std::vector<std::uint8_t> buffer(2048);
  ASSERT_EQ(listener.Receive(buffer, 1.0), frame.size);
  // THEN the listener's answer reaches the vehicle's port.
  ASSERT_TRUE(listener.Send(frame.view()));
  EXPECT_EQ(vehicle.Receive(buffer, 1.0), frame.size);
  EXPECT_NE(listener.Describe().find("<->"), std::string::npos) << listener.Describe();
}

TEST(UdpLink, ReceiveTimesOutWithNothing) {
  UdpLink link({"127.0.0.1", 0}, std::nullopt);
  std::vector<std::uint8_t> buffer(64);
  EXPECT_EQ(link.Receive(buffer, 0.01), 0u);
}

TEST(UdpLink, APortInUseIsAClearError) {
  UdpLink first({"127.0.0.1", 0}, std::nullopt);
  try {
    UdpLink second({"127.0.0.1", first.local_port()}, std::nullopt);
    FAIL() << "bound a port twice";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot bind 127.0.0.1:" +
                                         std::to_string(first.local_port())),
              std::string::npos)
        << e.what();
  }
}

TEST(OpenLink, ParsesTheAddressFormsAndNamesWhatIsWrong) {
  EXPECT_NE(OpenLink("udp://127.0.0.1:0"), nullptr);
  EXPECT_NE(OpenLink("udpout://127.0.0.1:14999"), nullptr);
  EXPECT_THROW(OpenLink("tcp://127.0.0.1:5760"), std::invalid_argument);
  try {
    OpenLink("udp://127.0.0.1:99999");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("port '99999'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(OpenLink("udp://not-an-ip:14540"), std::invalid_argument);
  EXPECT_THROW(OpenLink("serial:///dev/ttyS0:12345"), std::invalid_argument);  // odd baud
  EXPECT_THROW(OpenLink("serial:///nonexistent/tty:57600"), std::runtime_error);
}

TEST(SerialLink, CarriesFramesThroughAPty) {
  int master = -1, slave = -1;
  char name[256] = {};
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  {
    SerialLink link(name, 921600);
    Encoder encoder(1, 1);
    const Frame frame = encoder.Encode(CameraTrigger{5, 6});
    // The other end writes a frame in two pieces: the stream decoder joins them.
    ASSERT_EQ(write(master, frame.bytes.data(), 7), 7);
    ASSERT_EQ(write(master, frame.bytes.data() + 7, frame.size - 7),
              static_cast<ssize_t>(frame.size - 7));
    Decoder decoder;
    std::vector<std::uint8_t> buffer(512);
    int decoded = 0;
    for (int i = 0; i < 20 && decoded == 0; ++i) {
      const std::size_t n = link.Receive(buffer, 0.1);
      decoder.Feed(std::span<const std::uint8_t>(buffer.data(), n),
                   [&](const Decoded& d) { decoded += std::get<CameraTrigger>(d.message).seq == 6; });
    }
    EXPECT_EQ(decoded, 1);
    ASSERT_TRUE(link.Send(frame.view()));
    std::vector<std::uint8_t> echo(frame.size);
    std::size_t got = 0;
    for (int i = 0; i < 20 && got < frame.size; ++i) {
      const ssize_t n = read(master, echo.data() + got, frame.size - got);
      if (n > 0) got += static_cast<std::size_t>(n);
      else usleep(10000);
    }
    EXPECT_EQ(got, frame.size);
  }
  close(slave);
  close(master);
}

}  // namespace
}  // namespace cbfnav::mavlink
