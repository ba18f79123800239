// Waiting on a running kme-server instead of the wall clock: its loop's own clock and cycles (seen
// through the client library's status request) and its end of a TCP connection. A fixed sleep races
// a loaded machine; these wait as long as the server needs, up to a limit.
//
// Needs the client library (the test links kme::client).
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "kme/client/client.hpp"
#include "kme/testing/process.hpp"

namespace kme::testing {

// waits until the server's loop clock (status time) has run `seconds` past what it says now. For a
// window in which something must NOT happen (a held target, a motion that must not start): counted
// in the loop's own time, so the loop has run those cycles however slow the machine is. False when
// a status request fails or `limit` passes first.
inline bool loop_time_passes(client::Connection& c, double seconds,
                             std::chrono::milliseconds limit = std::chrono::seconds(20)) {
  const auto first = c.status();
  if (!first) return false;
  const double from = first->time;
  return eventually([&] {
    const auto s = c.status();
    return s && s->time >= from + seconds;
  }, limit);
}

// the same in loop cycles (status cycle), which go on while simulated time is paused
inline bool loop_cycles_pass(client::Connection& c, std::uint64_t cycles,
                             std::chrono::milliseconds limit = std::chrono::seconds(20)) {
  const auto first = c.status();
  if (!first) return false;
  const std::uint64_t from = first->cycle;
  return eventually([&] {
    const auto s = c.status();
    return s && s->cycle >= from + cycles;
  }, limit);
}

// bytes that the server end of an established loopback TCP connection (local port `server_port`,
// the client at `client_port`) has received and the server has not read yet: the rx_queue of
// /proc/net/tcp (and tcp6). -1 when there is no such connection (or no /proc).
inline long unread_by_server(int server_port, int client_port) {
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
      unsigned local = 0, remote = 0, state = 0;
      unsigned long tx = 0, rx = 0;
      // "  3: 0100007F:C350 0100007F:D4A2 01 00000000:00000000 ..."
      if (std::sscanf(line.c_str(), " %*u: %*[0-9A-Fa-f]:%x %*[0-9A-Fa-f]:%x %x %lx:%lx", &local, &remote, &state, &tx,
                      &rx) != 5)
        continue;
      if (state == 0x01 && static_cast<int>(local) == server_port && static_cast<int>(remote) == client_port)
        return static_cast<long>(rx);
    }
  }
  return -1;
}

}  // namespace kme::testing
