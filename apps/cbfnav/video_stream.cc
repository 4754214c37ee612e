#include "video_stream.h"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace cbfnav::app {
namespace {

constexpr int kTagCells = 32;

std::uint8_t TagCheck(std::uint32_t sequence) {
  return static_cast<std::uint8_t>(0xA5 ^ (sequence & 0xFF) ^ ((sequence >> 8) & 0xFF) ^
                                   ((sequence >> 16) & 0xFF));
}

bool StartsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

cv::Mat AppendTag(const cv::Mat& image, std::uint32_t sequence) {
  cv::Mat framed(image.rows + kTagRows, image.cols, CV_8UC1, cv::Scalar(0));
  image.copyTo(framed.rowRange(0, image.rows));
  const std::uint32_t word = (sequence & 0xFFFFFF) | (std::uint32_t{TagCheck(sequence & 0xFFFFFF)} << 24);
  const int cell = image.cols / kTagCells;
  for (int bit = 0; bit < kTagCells; ++bit) {
    if ((word >> bit) & 1u) {
      framed(cv::Rect(bit * cell, image.rows, cell, kTagRows)).setTo(255);
    }
  }
  return framed;
}

std::optional<std::uint32_t> ReadTag(const cv::Mat& frame) {
  if (frame.rows <= kTagRows || frame.cols < kTagCells * 4) return std::nullopt;
  cv::Mat grey = frame;
  if (frame.channels() == 3) cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  const int cell = frame.cols / kTagCells;
  const int top = frame.rows - kTagRows;
  std::uint32_t word = 0;
  for (int bit = 0; bit < kTagCells; ++bit) {
    // The cell's middle: the codec smears its edges.
    const cv::Rect middle(bit * cell + cell / 4, top + kTagRows / 4, cell / 2, kTagRows / 2);
    if (cv::mean(grey(middle))[0] > 127.5) word |= 1u << bit;
  }
  const std::uint32_t sequence = word & 0xFFFFFF;
  if ((word >> 24) != TagCheck(sequence)) return std::nullopt;
  return sequence;
}

std::string RtpSenderPipeline(const std::string& host, int port, int key_interval) {
  // Constant quality 14: near-lossless on the markers' edges (their corners are what PnP
  // fits), some 10 Mbit/s at 640x416 and 30 Hz, nothing for a loopback or Ethernet link.
  return "appsrc ! videoconvert ! video/x-raw,format=I420 ! x264enc tune=zerolatency "
         "speed-preset=ultrafast pass=qual quantizer=14 key-int-max=" + std::to_string(key_interval) +
         " ! rtph264pay config-interval=1 pt=96 ! udpsink host=" + host +
         " port=" + std::to_string(port) + " sync=false async=false";
}

std::string RtpReceiverPipeline(int port) {
  return "udpsrc port=" + std::to_string(port) +
         " caps=\"application/x-rtp, media=(string)video, clock-rate=(int)90000, "
         "encoding-name=(string)H264, payload=(int)96\" ! rtph264depay ! avdec_h264 ! "
         "videoconvert ! video/x-raw,format=GRAY8 ! appsink drop=true max-buffers=1 sync=false";
}

cv::VideoCapture OpenVideoSource(const std::string& source) {
  cv::VideoCapture capture;
  if (StartsWith(source, "udp:")) {
    const int port = std::stoi(source.substr(4));
    capture.open(RtpReceiverPipeline(port), cv::CAP_GSTREAMER);
  } else if (source.find('!') != std::string::npos) {
    capture.open(source, cv::CAP_GSTREAMER);
  } else if (!source.empty() && source.find_first_not_of("0123456789") == std::string::npos) {
    capture.open(std::stoi(source), cv::CAP_V4L2);
  } else if (StartsWith(source, "/dev/video")) {
    capture.open(source, cv::CAP_V4L2);
  } else {
    capture.open(source);
  }
  if (!capture.isOpened()) {
    throw std::runtime_error("video source '" + source +
                             "' cannot be opened (udp:PORT, /dev/videoN, N, a GStreamer "
                             "pipeline or a video file)");
  }
  return capture;
}

cv::VideoWriter OpenVideoSink(const std::string& sink, double fps, cv::Size size) {
  cv::VideoWriter writer;
  if (StartsWith(sink, "udp://")) {
    const std::string rest = sink.substr(6);
    const std::size_t colon = rest.rfind(':');
    if (colon == std::string::npos) throw std::runtime_error("video sink '" + sink + "': no :PORT");
    const int key_interval = std::max(1, static_cast<int>(fps / 2));
    writer.open(RtpSenderPipeline(rest.substr(0, colon), std::stoi(rest.substr(colon + 1)),
                                  key_interval),
                cv::CAP_GSTREAMER, 0, fps, size, false);
  } else {
    writer.open(sink, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, size, false);
  }
  if (!writer.isOpened()) {
    throw std::runtime_error("video sink '" + sink + "' cannot be opened (udp://HOST:PORT needs "
                             "OpenCV's GStreamer backend and x264enc; scripts/setup.sh)");
  }
  return writer;
}

}  // namespace cbfnav::app
