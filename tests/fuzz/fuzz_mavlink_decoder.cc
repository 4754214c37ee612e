// Fuzz target: bytes off a MAVLink link, fed to the decoder in chunks the input itself chooses
// (its first byte), as a serial stream would split them, then as one datagram. Every frame the
// decoder accepts must re-encode to a frame that decodes to the same message; whatever it rejects
// must be counted. Nothing may crash or throw.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "cbfnav/mavlink/codec.h"
#include "fuzz_contract.h"

namespace {

void CheckRoundTrip(const cbfnav::mavlink::Decoded& decoded) {
  cbfnav::mavlink::Encoder encoder(decoded.system_id, decoded.component_id);
  const cbfnav::mavlink::Frame frame = encoder.Encode(decoded.message);
  cbfnav::mavlink::Decoder again;
  int count = 0;
  again.Feed(frame.view(), [&](const cbfnav::mavlink::Decoded& d) {
    ++count;
    const std::string before = cbfnav::mavlink::ToString(decoded.message);
    const std::string after = cbfnav::mavlink::ToString(d.message);
    // NaN payloads print alike but compare unequal: compare the text.
    if (before != after) cbfnav::fuzz::Violation("a re-encoded frame decodes differently", after.c_str());
  });
  if (count != 1) cbfnav::fuzz::Violation("a decoded message does not re-encode", "");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  cbfnav::fuzz::AcceptsOrRejectsCleanly([&] {
    const std::span<const std::uint8_t> bytes(data, size);
    const std::size_t chunk = size > 0 ? 1 + data[0] % 64 : 1;
    cbfnav::mavlink::Decoder stream;
    long frames = 0;
    for (std::size_t at = 0; at < size; at += chunk) {
      stream.Feed(bytes.subspan(at, std::min(chunk, size - at)),
                  [&](const cbfnav::mavlink::Decoded& d) {
                    ++frames;
                    CheckRoundTrip(d);
                  });
    }
    stream.Flush();
    cbfnav::mavlink::Decoder datagram;
    long datagram_frames = 0;
    datagram.Feed(bytes, [&](const cbfnav::mavlink::Decoded&) { ++datagram_frames; });
    datagram.Flush();
    const cbfnav::mavlink::DecoderStats& s = stream.stats();
    if (frames != s.frames || datagram_frames != frames) {
      cbfnav::fuzz::Violation("chunking changed what was decoded", std::to_string(frames).c_str());
    }
    if (s.bytes_skipped < 0 || s.errors() < 0 || s.frames * 12 > static_cast<long>(size)) {
      cbfnav::fuzz::Violation("impossible decoder counts", "");
    }
  });
  return 0;
}
