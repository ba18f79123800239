// kme-emu servo: an emulated servo bus on a pseudo-terminal. The host opens the slave side like
// a USB serial adapter; bytes it writes arrive here, are decoded into packets and answered by the
// emulated servos after their return delay, at the wire's pace for the host's baud rate (a reply
// of n bytes is handed over when its last byte would have arrived: 10 bits per byte).
#include "emu.hpp"

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include "kme/servo/serial_port.hpp"
#include "servo_bus.hpp"

namespace kme::emu {

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using Clock = std::chrono::steady_clock;

std::string hex(std::span<const std::uint8_t> b) {
  static const char* d = "0123456789ABCDEF";
  std::string s;
  for (auto c : b) {
    if (!s.empty()) s += ' ';
    s += d[c >> 4];
    s += d[c & 15];
  }
  return s;
}

struct Pending {
  Clock::time_point at;
  std::vector<std::uint8_t> bytes;
};

}  // namespace

int run_servo_bus(const ServoOptions& o, ServoBusEmulator& bus) {
  // the pseudo-terminal: master here, the slave is the host's "serial port"
  const int master = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) {
    std::cerr << "kme-emu: cannot create a pseudo-terminal: " << std::strerror(errno) << "\n";
    return 1;
  }
  const std::string slave_path = ptsname(master);
  // keep a slave descriptor open: the bus survives the host closing and reopening its port
  const int slave = ::open(slave_path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  termios t{};
  if (slave < 0 || tcgetattr(slave, &t) != 0) {
    std::cerr << "kme-emu: cannot open " << slave_path << ": " << std::strerror(errno) << "\n";
    return 1;
  }
  cfmakeraw(&t);
  tcsetattr(slave, TCSANOW, &t);
  kme::servo::set_tty_baud(slave, o.baud);
  std::string device = slave_path;
  if (!o.link.empty()) {
    std::error_code ec;
    std::filesystem::remove(o.link, ec);
    std::filesystem::create_symlink(slave_path, o.link, ec);
    if (ec) {
      std::cerr << "kme-emu: cannot link " << o.link << " to " << slave_path << ": " << ec.message() << "\n";
      return 1;
    }
    device = o.link;
  }
  std::FILE* log = o.log.empty() ? nullptr : std::fopen(o.log.c_str(), "w");
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::cout << device << std::endl;
  std::cerr << "kme-emu: " << bus.servos().size() << " emulated " << kme::servo::to_string(bus.protocol())
            << " servos at " << o.baud << " baud on " << device
            << (device != slave_path ? " (" + slave_path + ")" : std::string()) << "; stop with Ctrl+C" << std::endl;

  const auto start = Clock::now();
  auto seconds = [&](Clock::time_point tp) { return std::chrono::duration<double>(tp - start).count(); };
  std::deque<Pending> queue;
  std::vector<std::uint8_t> rx;
  rx.reserve(8192);
  auto bus_free = start;
  auto last_physics = start, last_state = start;
  kme::servo::Frame frame;
  std::uint8_t buf[4096];
  auto write_state = [&] {
    if (o.state.empty()) return;
    const std::string tmp = o.state + ".tmp";
    { std::ofstream(tmp) << bus.state_text(); }
    std::filesystem::rename(tmp, o.state);
  };

  while (!g_stop) {
    auto now = Clock::now();
    // hand over the replies that are due
    while (!queue.empty() && queue.front().at <= now) {
      const auto& b = queue.front().bytes;
      std::size_t done = 0;
      while (done < b.size()) {
        const ssize_t n = ::write(master, b.data() + done, b.size() - done);
        if (n > 0) done += static_cast<std::size_t>(n);
        else if (errno != EAGAIN && errno != EINTR) break;
      }
      if (log) std::fprintf(log, "tx %.6f %s\n", seconds(now), hex(b).c_str());
      queue.pop_front();
    }
    // wait for bytes, or for the next reply to be due (at most 2 ms: the physics ticks)
    auto wake = now + std::chrono::milliseconds(2);
    if (!queue.empty() && queue.front().at < wake) wake = queue.front().at;
    const auto wait_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(wake - now).count();
    pollfd p{master, POLLIN, 0};
    timespec ts{static_cast<time_t>(wait_ns / 1000000000), static_cast<long>(std::max<long long>(0, wait_ns % 1000000000))};
    ::ppoll(&p, 1, &ts, nullptr);
    const ssize_t got = ::read(master, buf, sizeof buf);
    now = Clock::now();
    if (got > 0) {
      rx.insert(rx.end(), buf, buf + got);
      // what the host's port is set to: the servos at another speed hear only noise
      const int host_baud = kme::servo::tty_baud(master);
      const int wire_baud = host_baud > 0 ? host_baud : o.baud;
      for (;;) {
        std::size_t used = 0;
        const auto r = kme::servo::decode(bus.protocol(), rx, frame, used);
        std::vector<std::uint8_t> packet(rx.begin(), rx.begin() + static_cast<long>(used));
        rx.erase(rx.begin(), rx.begin() + static_cast<long>(used));
        // an echoing adapter hands back what the host sent, as it went out on the bus
        if (o.echo && !packet.empty()) {
          const auto at = std::max(now, queue.empty() ? now : queue.back().at);
          queue.push_back({at, packet});
        }
        if (r == kme::servo::DecodeResult::incomplete) break;
        if (r != kme::servo::DecodeResult::frame) {
          bus.bad_packet();
          if (log) std::fprintf(log, "bad %.6f %s\n", seconds(now), hex(packet).c_str());
          continue;
        }
        if (log) std::fprintf(log, "rx %.6f %s\n", seconds(now), hex(packet).c_str());
        // the request has just arrived in full; the replies follow one after the other
        const auto wire = [&](std::size_t bytes) {
          return std::chrono::nanoseconds(static_cast<long long>(bytes) * 10 * 1000000000LL / wire_baud);
        };
        // with wire timing, the request itself occupied the bus for its bytes (the host's write
        // to the pty returned at once), and the replies follow it
        auto arrived = now;
        if (o.wire_time) {
          arrived = std::max(now, bus_free) + wire(packet.size());
          bus_free = arrived;
        }
        bus.handle(frame, host_baud, seconds(now), [&](Reply reply) {
          auto begin = std::max(arrived, bus_free) + std::chrono::nanoseconds(static_cast<long long>(reply.delay_s * 1e9));
          auto end = o.wire_time ? begin + wire(reply.bytes.size()) : begin;
          bus_free = end;
          queue.push_back({end, std::move(reply.bytes)});
        });
      }
    }
    // the servos move
    const double dt = std::chrono::duration<double>(now - last_physics).count();
    if (dt >= 0.001) {
      bus.advance(dt, seconds(now));
      last_physics = now;
    }
    if (now - last_state >= std::chrono::milliseconds(50)) {
      write_state();
      last_state = now;
    }
    if (log && now - last_state < std::chrono::milliseconds(1)) std::fflush(log);
  }
  write_state();
  if (log) std::fclose(log);
  if (!o.link.empty()) {
    std::error_code ec;
    std::filesystem::remove(o.link, ec);
  }
  ::close(slave);
  ::close(master);
  std::cerr << "kme-emu: stopped (" << bus.bad_packets() << " bad packets)" << std::endl;
  return 0;
}

}  // namespace kme::emu
