// kme/servo/bus.hpp - request and reply on a servo bus: the transactions of Dynamixel 1.0/2.0 and
// Feetech (ping, read, write, sync write, sync read, bulk read) over a SerialPort, with deadlines
// sized from the bytes on the wire. Construction allocates; the transactions do not, so the
// server's control loop calls them every cycle. Used by the servo backends and `kme servo`.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <span>
#include <string_view>

#include "kme/servo/packets.hpp"
#include "kme/servo/serial_port.hpp"

namespace kme::servo {

enum class BusResult {
  ok,
  timeout,       // no (whole) reply in time
  bad_checksum,  // a reply whose checksum / CRC is wrong
  bad_reply,     // a reply of the wrong shape (length)
  io_error,      // the port failed (unplugged)
};
std::string_view to_string(BusResult r);

struct BusStats {
  std::uint64_t packets_sent = 0, bytes_sent = 0, bytes_received = 0;
  std::uint64_t timeouts = 0, checksum_errors = 0, bad_replies = 0, status_errors = 0, stray_bytes = 0;
  // packets that came back byte for byte as sent: a half-duplex adapter without echo cancellation
  // (skipped; with Dynamixel 1.0 and Feetech an echoed request would read as a status packet)
  std::uint64_t echoes = 0;
};

class ServoBus {
 public:
  using Clock = SerialPort::Clock;

  ServoBus(SerialPort& port, Protocol protocol);
  Protocol protocol() const { return protocol_; }
  SerialPort& port() { return port_; }
  // what a reply may take beyond its bytes on the wire: the servo's return delay, the adapter's
  // latency (default 3 ms)
  void set_reply_slack(std::chrono::microseconds slack) { slack_ = slack; }
  const BusStats& stats() const { return stats_; }

  // PING; the model number and firmware (2.0 answers them; 1.0 and Feetech read them after the ping)
  BusResult ping(std::uint8_t id, std::uint16_t* model, std::uint8_t* firmware, std::uint8_t* error);
  // 2.0 broadcast PING: every servo answers in id order; calls found(id, model, firmware) per answer
  template <class Found>
  void ping_all(Found&& found, std::chrono::microseconds wait);
  BusResult read(std::uint8_t id, std::uint16_t address, std::span<std::uint8_t> out, std::uint8_t* error);
  BusResult write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data, std::uint8_t* error);
  // a write to every servo at once (broadcast id: no reply)
  BusResult write_broadcast(std::uint16_t address, std::span<const std::uint8_t> data);
  BusResult sync_write(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids,
                       std::span<const std::uint8_t> data);
  // SYNC READ (2.0, Feetech STS) or BULK READ of one range (1.0 MX): `length` bytes from each id
  // into out[i * length], results[i] and errors[i] per id, in id order
  void sync_read(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids,
                 std::span<std::uint8_t> out, std::span<BusResult> results, std::span<std::uint8_t> errors,
                 bool bulk = false);

  // sends a prepared packet; false on an I/O error
  bool send(std::span<const std::uint8_t> packet);
  // the next status packet from `id` (others are skipped as stray) until the deadline
  BusResult receive(std::uint8_t id, Frame& frame, Clock::time_point deadline);

  // bytes-on-the-wire time of n bytes at the port's baud rate
  std::chrono::microseconds wire_time(std::size_t bytes) const;

 private:
  BusResult receive_any(Frame& frame, Clock::time_point deadline);

  SerialPort& port_;
  Protocol protocol_;
  std::chrono::microseconds slack_{3000};
  BusStats stats_;
  std::array<std::uint8_t, kMaxPacket> tx_{};
  std::array<std::uint8_t, 4 * kMaxPacket> rx_{};
  std::size_t rx_len_ = 0;
  std::size_t echo_len_ = 0;  // bytes of tx_ that may still come back as an echo
  Frame frame_;
};

template <class Found>
void ServoBus::ping_all(Found&& found, std::chrono::microseconds wait) {
  const std::size_t n = build_ping(protocol_, kBroadcastId, tx_);
  port_.discard_input();
  rx_len_ = 0;
  if (!send(std::span<const std::uint8_t>(tx_.data(), n))) return;
  const auto deadline = Clock::now() + wait;
  while (receive_any(frame_, deadline) == BusResult::ok)
    if (frame_.param_count == 3 && frame_.is_status(protocol_))  // a PING reply: model and firmware only
      found(frame_.id, static_cast<std::uint16_t>(frame_.param_bytes[0] | frame_.param_bytes[1] << 8),
            frame_.param_bytes[2]);
}

}  // namespace kme::servo
