// Fuzz target: LoLA packets (MessagePack), sensor and actuator, as the Nao backend and the LoLA
// emulator decode them from the socket.
#include <array>
#include <span>

#include "fuzz_common.hpp"
#include "kme/lola/lola.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kme::lola;
  std::span<const std::uint8_t> in(data, size);
  std::array<char, 128> error{};
  SensorData sensors;
  std::size_t consumed = 0;
  if (decode(in, sensors, &consumed, error) == DecodeResult::ok)
    kme::fuzz::expect(consumed > 0 && consumed <= size, "a sensor packet lies within the bytes read");
  ActuatorData actuators;
  consumed = 0;
  if (decode(in, actuators, &consumed, error) == DecodeResult::ok) {
    kme::fuzz::expect(consumed > 0 && consumed <= size, "an actuator packet lies within the bytes read");
    // what decodes encodes again
    std::array<std::uint8_t, 4096> out{};
    kme::fuzz::expect(encode(actuators, out) > 0, "a decoded actuator packet encodes");
  }
  return 0;
}
