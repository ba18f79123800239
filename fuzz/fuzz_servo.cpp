// Fuzz target: serial servo packets (Dynamixel 1.0 / 2.0, Feetech) as the backends decode a byte
// stream from the bus: every call makes progress or waits for more, never reads past the input.
#include <span>

#include "fuzz_common.hpp"
#include "kme/servo/packets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kme::servo;
  for (Protocol p : {Protocol::dxl1, Protocol::dxl2, Protocol::feetech_sts, Protocol::feetech_scs}) {
    std::span<const std::uint8_t> in(data, size);
    Frame frame;
    for (int guard = 0; !in.empty(); ++guard) {
      kme::fuzz::expect(guard <= static_cast<int>(size), "decoding a stream ends");
      std::size_t consumed = 0;
      const auto r = decode(p, in, frame, consumed);
      kme::fuzz::expect(consumed <= in.size(), "a packet never extends past the bytes read");
      if (r == DecodeResult::frame) {
        kme::fuzz::expect(consumed > 0, "a packet has bytes");
        kme::fuzz::expect(frame.param_count <= kMaxParams, "parameters fit the frame");
      } else if (r != DecodeResult::incomplete) {
        kme::fuzz::expect(consumed > 0, "a bad packet is skipped");
      } else if (consumed == 0) {
        break;  // waits for more bytes
      }
      in = in.subspan(consumed);
    }
  }
  return 0;
}
