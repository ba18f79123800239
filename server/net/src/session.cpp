// One client connection: reading and framing lines, the outgoing queue, closing.
#include "net_internal.hpp"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include "kme/numbers.hpp"

namespace kme::server {

Session::Session(NetServer::Impl& server, asio::ip::tcp::socket socket, int id_)
    : id(id_), server_(server), socket_(std::move(socket)) {
  std::error_code ec;
  auto ep = socket_.remote_endpoint(ec);
  address = ec ? std::string("?") : ep.address().to_string();
  peer = ec ? std::string("?") : address + ":" + std::to_string(ep.port());
  // slider targets must not wait for Nagle; a peer that vanishes is noticed eventually
  socket_.set_option(asio::ip::tcp::no_delay(true), ec);
  socket_.set_option(asio::socket_base::keep_alive(true), ec);
  // a peer whose network vanished (Wi-Fi gone) counts as broken after about 5 s of silence, and
  // after 10 s of unacknowledged output: the robot then holds its pose (docs/protocol.md, Control)
  [[maybe_unused]] int fd = socket_.native_handle();
#if defined(TCP_KEEPIDLE) && defined(TCP_KEEPINTVL) && defined(TCP_KEEPCNT)
  int idle = 3, interval = 1, count = 2;
  setsockopt(fd, IPPROTO_TCP, TCP_KEEPIDLE, &idle, sizeof idle);
  setsockopt(fd, IPPROTO_TCP, TCP_KEEPINTVL, &interval, sizeof interval);
  setsockopt(fd, IPPROTO_TCP, TCP_KEEPCNT, &count, sizeof count);
#endif
#ifdef TCP_USER_TIMEOUT
  unsigned int user_timeout_ms = 10000;
  setsockopt(fd, IPPROTO_TCP, TCP_USER_TIMEOUT, &user_timeout_ms, sizeof user_timeout_ms);
#endif
  quiet_since = last_heard = connected_at = Clock::now();
}

void Session::start() { read(); }

void Session::read() {
  if (closed_ || close_when_flushed_) return;
  socket_.async_read_some(asio::buffer(buffer_), [self = shared_from_this()](std::error_code ec, std::size_t n) {
    if (self->closed_) return;
    if (ec) {
      self->close(ec == asio::error::eof ? "end of stream" : ec.message());
      return;
    }
    self->handle_bytes(n);
    self->read();
  });
}

void Session::handle_bytes(std::size_t n) {
  lines_.clear();
  framer_.feed(std::string_view(buffer_.data(), n), lines_);
  if (!lines_.empty()) {
    quiet_since = last_heard = Clock::now();
    held_for_silence = false;
  }
  for (const auto& line : lines_) {
    if (closed_ || close_when_flushed_) break;
    handle_line(line);
  }
  flush_set();
}

void Session::handle_line(const protocol::LineFramer::Line& line) {
  if (line.overlong) {
    flush_set();
    reply_error(protocol::too_long, "line longer than " + std::to_string(protocol::max_line_bytes) +
                                        " bytes, discarded");
    return;
  }
  if (line.text.empty()) return;  // a blank line is no request
  auto m = protocol::parse(line.text);
  if (m.is_error) {  // a client's error line is not a request: answering it could loop forever
    server_.log("client " + std::to_string(id) + " sent: " + excerpt(line.text, 80));
    return;
  }
  if (m.word != "set") flush_set();
  dispatch(m);
}

void Session::flush_set() {
  if (!set_pending_) return;
  set_pending_ = false;
  if (closed_) return;  // it left (and the robot holds): nothing more from it
  // another session cannot have taken control in between: this runs before the read handler returns
  server_.loop.set_target(set_values_);
}

void Session::send(const std::string& line) {
  if (closed_) return;
  pending_ += line;
  pending_ += '\n';
  if (!extended) pending_ += '\0';  // as the original server did
  if (pending_.size() + writing_.size() > server_.options.max_queued_bytes) {
    close("client does not read: more than " + std::to_string(server_.options.max_queued_bytes) +
          " bytes queued");
    return;
  }
  write();
}

bool Session::send_stream(const std::string& line) {
  if (closed_ || close_when_flushed_) return false;
  if (pending_.size() + writing_.size() > server_.options.stream_skip_bytes) return false;
  send(line);
  return true;
}

void Session::write() {
  if (write_busy_ || closed_ || pending_.empty()) return;
  writing_.swap(pending_);
  pending_.clear();
  write_busy_ = true;
  asio::async_write(socket_, asio::buffer(writing_), [self = shared_from_this()](std::error_code ec, std::size_t) {
    self->write_busy_ = false;
    if (self->closed_) return;
    if (ec) {
      self->close("write failed: " + ec.message());
      return;
    }
    self->writing_.clear();
    if (!self->pending_.empty()) {
      self->write();
    } else if (self->close_when_flushed_) {
      self->close("client sent disconnect");
    }
  });
}

void Session::close_after_flush() {
  if (closed_) return;
  close_when_flushed_ = true;
  closing_since_ = Clock::now();
  if (!write_busy_ && pending_.empty()) close("client sent disconnect");
}

void Session::close_with_error(int code, const std::string& text) {
  if (closed_ || close_when_flushed_) return;
  send(protocol::error_line(code, text));
  server_.log("client " + std::to_string(id) + ": error " + std::to_string(code) + " " + text);
  close_after_flush();
}

void Session::close(const std::string& why) {
  if (closed_) return;
  closed_ = true;
  std::error_code ec;
  socket_.shutdown(asio::ip::tcp::socket::shutdown_both, ec);
  socket_.close(ec);
  server_.session_closed(*this, why);
}

}  // namespace kme::server
