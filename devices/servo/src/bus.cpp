// Transactions on a servo bus (bus.hpp).
#include "kme/servo/bus.hpp"

#include <cstring>

namespace kme::servo {

std::string_view to_string(BusResult r) {
  switch (r) {
    case BusResult::ok: return "ok";
    case BusResult::timeout: return "no answer";
    case BusResult::bad_checksum: return "bad checksum";
    case BusResult::bad_reply: return "malformed reply";
    case BusResult::io_error: return "port error";
  }
  return "?";
}

ServoBus::ServoBus(SerialPort& port, Protocol protocol) : port_(port), protocol_(protocol) {}

std::chrono::microseconds ServoBus::wire_time(std::size_t bytes) const {
  const int baud = port_.baud() > 0 ? port_.baud() : 1000000;
  return std::chrono::microseconds(static_cast<long long>(bytes) * 10 * 1000000 / baud + 1);
}

bool ServoBus::send(std::span<const std::uint8_t> packet) {
  if (packet.empty()) return false;
  // whatever is still in the input (a late reply to an earlier request) is stale now
  port_.discard_input();
  rx_len_ = 0;
  const bool ok = port_.write_all(packet, Clock::now() + wire_time(packet.size()) + std::chrono::milliseconds(50));
  if (ok) {
    ++stats_.packets_sent;
    stats_.bytes_sent += packet.size();
  }
  // its echo, if the adapter echoes, is compared against tx_ (every packet is built there)
  echo_len_ = ok && packet.data() == tx_.data() ? packet.size() : 0;
  return ok;
}

BusResult ServoBus::receive_any(Frame& frame, Clock::time_point deadline) {
  for (;;) {
    // an adapter that echoes what is sent: the packet's own bytes come back first; skipped
    if (echo_len_ > 0 && rx_len_ > 0) {
      const std::size_t k = rx_len_ < echo_len_ ? rx_len_ : echo_len_;
      if (std::memcmp(rx_.data(), tx_.data(), k) != 0) {
        echo_len_ = 0;  // a reply (or noise), no echo
      } else if (rx_len_ >= echo_len_) {
        std::memmove(rx_.data(), rx_.data() + echo_len_, rx_len_ - echo_len_);
        rx_len_ -= echo_len_;
        echo_len_ = 0;
        ++stats_.echoes;
        continue;
      }
    }
    if (rx_len_ > 0 && echo_len_ == 0) {
      std::size_t used = 0;
      const DecodeResult r = decode(protocol_, std::span<const std::uint8_t>(rx_.data(), rx_len_), frame, used);
      if (r != DecodeResult::incomplete || used > 0) {
        // drop what was decoded (or skipped)
        std::memmove(rx_.data(), rx_.data() + used, rx_len_ - used);
        rx_len_ -= used;
      }
      if (r == DecodeResult::frame) return BusResult::ok;
      if (r == DecodeResult::bad_checksum) {
        ++stats_.checksum_errors;
        return BusResult::bad_checksum;
      }
      if (r == DecodeResult::bad_length) {
        ++stats_.bad_replies;
        continue;
      }
      if (used > 0 && r == DecodeResult::incomplete) stats_.stray_bytes += used;
    }
    if (rx_len_ == rx_.size()) rx_len_ = 0;  // garbage filled the buffer
    const long n = port_.read_some(std::span<std::uint8_t>(rx_.data() + rx_len_, rx_.size() - rx_len_), deadline);
    if (n < 0) return BusResult::io_error;
    if (n == 0) {
      ++stats_.timeouts;
      return BusResult::timeout;
    }
    rx_len_ += static_cast<std::size_t>(n);
    stats_.bytes_received += static_cast<std::size_t>(n);
  }
}

BusResult ServoBus::receive(std::uint8_t id, Frame& frame, Clock::time_point deadline) {
  for (;;) {
    const BusResult r = receive_any(frame, deadline);
    if (r != BusResult::ok) return r;
    if (frame.id == id && frame.is_status(protocol_)) {
      if (frame.status_error(protocol_)) ++stats_.status_errors;
      return BusResult::ok;
    }
    ++stats_.bad_replies;  // someone else's reply, or our own echo: skip it
  }
}

BusResult ServoBus::ping(std::uint8_t id, std::uint16_t* model, std::uint8_t* firmware, std::uint8_t* error) {
  const std::size_t n = build_ping(protocol_, id, tx_);
  if (!send(std::span<const std::uint8_t>(tx_.data(), n))) return BusResult::io_error;
  const auto deadline = Clock::now() + wire_time(n + status_size(protocol_, 3)) + slack_;
  BusResult r = receive(id, frame_, deadline);
  if (r != BusResult::ok) return r;
  if (error) *error = frame_.status_error(protocol_);
  if (protocol_ == Protocol::dxl2) {
    if (frame_.param_count < 3) return BusResult::bad_reply;
    if (model) *model = static_cast<std::uint16_t>(frame_.param_bytes[0] | frame_.param_bytes[1] << 8);
    if (firmware) *firmware = frame_.param_bytes[2];
    return BusResult::ok;
  }
  // 1.0 and Feetech: the model number is in the control table (Dynamixel at 0, Feetech at 3)
  const bool feetech = protocol_ != Protocol::dxl1;
  std::uint8_t buf[2];
  if ((r = read(id, feetech ? 3 : 0, buf, nullptr)) != BusResult::ok) return r;
  if (model) *model = get_u16(protocol_, buf);
  std::uint8_t fw = 0;
  if ((r = read(id, feetech ? 0 : 2, std::span<std::uint8_t>(&fw, 1), nullptr)) != BusResult::ok) return r;
  if (firmware) *firmware = fw;
  return BusResult::ok;
}

BusResult ServoBus::read(std::uint8_t id, std::uint16_t address, std::span<std::uint8_t> out, std::uint8_t* error) {
  const std::size_t n = build_read(protocol_, id, address, static_cast<std::uint16_t>(out.size()), tx_);
  if (n == 0) return BusResult::bad_reply;
  if (!send(std::span<const std::uint8_t>(tx_.data(), n))) return BusResult::io_error;
  const auto deadline = Clock::now() + wire_time(n + status_size(protocol_, out.size())) + slack_;
  const BusResult r = receive(id, frame_, deadline);
  if (r != BusResult::ok) return r;
  if (error) *error = frame_.status_error(protocol_);
  if (frame_.param_count != out.size()) {
    // a servo that refuses the read (a status error) answers without data
    if (frame_.param_count == 0 && frame_.status_error(protocol_)) return BusResult::ok;
    ++stats_.bad_replies;
    return BusResult::bad_reply;
  }
  std::memcpy(out.data(), frame_.param_bytes.data(), out.size());
  return BusResult::ok;
}

BusResult ServoBus::write(std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data,
                          std::uint8_t* error) {
  const std::size_t n = build_write(protocol_, id, address, data, tx_);
  if (n == 0) return BusResult::bad_reply;
  if (!send(std::span<const std::uint8_t>(tx_.data(), n))) return BusResult::io_error;
  if (id == kBroadcastId) return BusResult::ok;
  const auto deadline = Clock::now() + wire_time(n + status_size(protocol_, 0)) + slack_;
  const BusResult r = receive(id, frame_, deadline);
  if (r == BusResult::ok && error) *error = frame_.status_error(protocol_);
  return r;
}

BusResult ServoBus::write_broadcast(std::uint16_t address, std::span<const std::uint8_t> data) {
  return write(kBroadcastId, address, data, nullptr);
}

BusResult ServoBus::sync_write(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids,
                               std::span<const std::uint8_t> data) {
  const std::size_t n = build_sync_write(protocol_, address, length, ids, data, tx_);
  if (n == 0) return BusResult::bad_reply;
  return send(std::span<const std::uint8_t>(tx_.data(), n)) ? BusResult::ok : BusResult::io_error;
}

void ServoBus::sync_read(std::uint16_t address, std::uint16_t length, std::span<const std::uint8_t> ids,
                         std::span<std::uint8_t> out, std::span<BusResult> results, std::span<std::uint8_t> errors,
                         bool bulk) {
  const std::size_t count = ids.size();
  for (std::size_t i = 0; i < count; ++i) {
    results[i] = BusResult::timeout;
    errors[i] = 0;
  }
  std::size_t n = 0;
  if (bulk) {
    std::array<BulkReadItem, 253> items;
    for (std::size_t i = 0; i < count && i < items.size(); ++i) items[i] = {ids[i], address, length};
    n = build_bulk_read(protocol_, std::span<const BulkReadItem>(items.data(), count), tx_);
  } else {
    n = build_sync_read(protocol_, address, length, ids, tx_);
  }
  if (n == 0 || !send(std::span<const std::uint8_t>(tx_.data(), n))) {
    for (std::size_t i = 0; i < count; ++i) results[i] = BusResult::io_error;
    return;
  }
  // replies come in id order, each after the one before it: the deadline moves on with each
  const auto one = wire_time(status_size(protocol_, length));
  auto deadline = Clock::now() + wire_time(n) + one + slack_;
  std::size_t next = 0;
  while (next < count) {
    const BusResult r = receive_any(frame_, deadline);
    if (r == BusResult::timeout || r == BusResult::io_error) {
      for (std::size_t i = next; i < count; ++i) results[i] = r;
      return;
    }
    if (r == BusResult::bad_checksum) {  // whose it was is unknown: the one expected
      results[next++] = r;
      deadline = Clock::now() + one + slack_;
      continue;
    }
    if (r != BusResult::ok || !frame_.is_status(protocol_)) continue;
    // find the id answering; the ones before it did not answer
    std::size_t k = next;
    while (k < count && ids[k] != frame_.id) ++k;
    if (k == count) {
      ++stats_.bad_replies;
      continue;
    }
    stats_.timeouts += k - next;  // the ones skipped did not answer
    next = k + 1;
    errors[k] = frame_.status_error(protocol_);
    if (errors[k]) ++stats_.status_errors;
    if (frame_.param_count == length) {
      std::memcpy(out.data() + k * length, frame_.param_bytes.data(), length);
      results[k] = BusResult::ok;
    } else {
      ++stats_.bad_replies;
      results[k] = BusResult::bad_reply;
    }
    deadline = Clock::now() + one + slack_;
  }
}

}  // namespace kme::servo
