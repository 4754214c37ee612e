#pragma once

// The camera stream between `cbfnav sitl` and `cbfnav offboard`: RTP H.264 over UDP through
// OpenCV's GStreamer backend (as PX4's Gazebo camera streams to port 5600), a video file, or a
// V4L2 device (a RealSense's colour or infrared node).

#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core/mat.hpp>
#include <opencv2/videoio.hpp>

namespace cbfnav::app {

/// Rows the simulator appends below each rendered image to carry the frame's sequence number,
/// which the offboard app matches with the vehicle's CAMERA_TRIGGER (the exposure time). A real
/// camera's frames have no tag: the offboard app tells them by their height (the calibration's).
inline constexpr int kTagRows = 16;

/// The image (8-bit grey) with the tag strip below: 32 cells across, black or white, the
/// sequence number's 24 low bits and an 8-bit check.
cv::Mat AppendTag(const cv::Mat& image, std::uint32_t sequence);

/// The sequence number in a frame's last kTagRows rows; nullopt when the check fails.
std::optional<std::uint32_t> ReadTag(const cv::Mat& frame);

/// The GStreamer pipeline that sends grey frames as RTP H.264 to host:port (x264 tuned for zero
/// latency at constant quality 14, a key frame every `key_interval` frames so a late receiver
/// starts quickly).
std::string RtpSenderPipeline(const std::string& host, int port, int key_interval);

/// The receiving pipeline of udp:PORT, QGroundControl's for PX4's camera, ending in an appsink
/// that keeps only the newest frame.
std::string RtpReceiverPipeline(int port);

/// Opens a camera source: "udp:PORT" (RTP H.264 on UDP, default udp:5600), "/dev/videoN" or a
/// bare number (V4L2), a GStreamer pipeline (anything with a '!'), or a video file. Throws
/// std::runtime_error naming the source when OpenCV cannot open it.
cv::VideoCapture OpenVideoSource(const std::string& source);

/// Opens where the simulator's camera goes: "udp://HOST:PORT" (RTP H.264) or a file (.avi, MJPG).
/// Throws std::runtime_error naming the sink when OpenCV cannot open it.
cv::VideoWriter OpenVideoSink(const std::string& sink, double fps, cv::Size size);

}  // namespace cbfnav::app
