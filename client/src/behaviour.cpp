// The behaviour requests of docs/protocol.md (behaviour_clear, _motion, _line, _run, _stop): one
// upload for kme play FILE.kbeh and the editor's Behaviour view.
#include "client_internal.hpp"

namespace kme::client {

using namespace detail;

Status Connection::upload_behaviour(std::string_view text, const std::vector<Motion>& motions,
                                    const std::vector<std::string>& names, Millis timeout) {
  if (motions.size() != names.size()) return make_error(Error::Kind::invalid, "one name per motion");
  if (auto s = expect_ok("behaviour_clear", "behaviour_clear", timeout); !s) return s;
  // each motion, then its name
  for (std::size_t m = 0; m < motions.size(); ++m) {
    auto fail = [&](Error e) {
      e.text = "motion " + names[m] + ": " + e.text;
      return e;
    };
    if (auto up = upload_motion(motions[m], timeout); !up) return fail(up.error());
    if (auto s = expect_ok("behaviour_motion%" + names[m], "behaviour_motion", timeout); !s) return fail(s.error());
  }
  // the text, a line per request (pipelined), comments cut here; a '\r' before the '\n' dropped
  std::vector<std::string> lines;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t eol = std::min(text.find('\n', at), text.size());
    std::string line(text.substr(at, eol - at));
    if (eol == text.size() && line.empty()) break;  // nothing after the last line break
    at = eol + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    lines.push_back("behaviour_line%" + line);
  }
  auto replies = request_all(lines, timeout);
  if (!replies) return replies.error();
  for (std::size_t i = 0; i < replies->size(); ++i) {
    const auto& r = (*replies)[i];
    if (r.is_error) {
      auto e = server_error(r);
      e.text = "line " + std::to_string(i + 1) + ": " + e.text;
      return e;
    }
    if (r.word != "ok" || r.fields.empty() || r.fields[0] != "behaviour_line")
      return make_error(Error::Kind::protocol, "unexpected reply '" + reply_text(r) + "' to behaviour_line");
  }
  return Done{};
}

Result<int> Connection::run_behaviour(bool detached, Millis timeout) {
  const std::string line = detached ? "behaviour_run%detached" : "behaviour_run";
  auto reply = expect(line, "ok", timeout);
  if (!reply) return reply.error();
  const auto nodes = reply->fields.size() >= 2 && reply->fields[0] == "behaviour_run"
                         ? parse_integer(reply->fields[1], 0, 100000000) : std::nullopt;
  if (!nodes) return make_error(Error::Kind::protocol, "unexpected reply '" + reply_text(*reply) + "' to " + line);
  return static_cast<int>(*nodes);
}

Status Connection::stop_behaviour(Millis timeout) { return expect_ok("behaviour_stop", "behaviour_stop", timeout); }

}  // namespace kme::client
