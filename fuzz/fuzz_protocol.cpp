// Fuzz target: the wire protocol's line framing and message parsing, as kme-server and the client
// library use them on every byte a peer sends.
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "kme/protocol/protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kme;
  const auto bytes = fuzz::text_of(data, size);
  // framing does not depend on how the bytes were cut into reads
  std::vector<protocol::LineFramer::Line> whole, pieces;
  protocol::LineFramer a, b;
  a.feed(bytes, whole);
  const std::size_t step = size == 0 ? 1 : 1 + data[0] % 7;
  for (std::size_t at = 0; at < size; at += step) b.feed(bytes.substr(at, step), pieces);
  fuzz::expect(whole.size() == pieces.size(), "the same lines however the bytes arrive");
  for (std::size_t i = 0; i < whole.size(); ++i) {
    fuzz::expect(whole[i].text == pieces[i].text && whole[i].overlong == pieces[i].overlong, "the same line");
    fuzz::expect(whole[i].text.size() < protocol::max_line_bytes, "no line beyond the limit");
  }
  fuzz::expect(a.pending() < protocol::max_line_bytes, "what waits for a newline is bounded");

  for (const auto& line : whole) {
    const auto m = protocol::parse(line.text);
    if (m.is_error) fuzz::expect(m.error_code >= 0 && m.error_code <= 999, "an error code is three digits or 0");
    // every field as a number, and the fields as a pose of the robot's size
    for (const auto& f : m.fields) {
      protocol::Error e;
      if (auto v = protocol::parse_number(f, "value", &e)) fuzz::expect(std::isfinite(*v), "numbers are finite");
      else fuzz::expect(!e.text.empty(), "a refused number says why");
    }
    protocol::Error e;
    if (auto pose = protocol::parse_pose(m.fields, 0, m.fields.size(), true, &e))
      for (const auto& v : *pose) fuzz::expect(!v || std::isfinite(*v), "pose values are finite");
    // an error line stays one line
    const auto reply = protocol::error_line(400, line.text);
    fuzz::expect(reply.find('\n') == std::string::npos && reply.find('\r') == std::string::npos, "replies are one line");
  }
  return 0;
}
