// Private: what the loop and the backends share: a button press kept in a fixed buffer.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <string>

#include "kme/runtime/hardware.hpp"

namespace kme::server::detail {

// A button press kept until the loop reports it, in a fixed buffer: the control thread must not
// allocate. Names longer than kMax are cut.
class PendingButton {
 public:
  static constexpr std::size_t kMax = 63;
  void press(const std::string& name) {
    len_ = name.size() < kMax ? name.size() : kMax;
    name.copy(buf_.data(), len_);
    pressed_ = true;
  }
  // reports the press into `out` (allocation-free while out.capacity() >= kMax) and clears it
  void take(std::string& out) {
    if (pressed_) {
      out.assign(buf_.data(), len_);
      pressed_ = false;
    } else if (!out.empty()) {
      out.clear();
    }
  }
  void clear() { pressed_ = false; }

 private:
  std::array<char, kMax + 1> buf_{};
  std::size_t len_ = 0;
  bool pressed_ = false;
};

}  // namespace kme::server::detail
