// B-Human's configuration syntax, angles and motions (bhuman_cfg.hpp).
#include "bhuman_cfg.hpp"

#include <cmath>
#include <numbers>

#include "formats_internal.hpp"
#include "kme/numbers.hpp"

namespace kme::detail::bhuman {

const Value* Value::field(std::string_view name) const {
  for (const Field& f : fields)
    if (f.name == name) return &f.value;
  return nullptr;
}

namespace {

class Parser {
 public:
  Parser(std::string_view text, const std::string& file, Diagnostics& diags) : text_(text), file_(file), diags_(diags) {}

  // the top level: entries up to the end
  std::optional<Value> file() {
    Value top;
    top.kind = Value::Kind::record;
    top.line = 1;
    if (!entries(top, 0, false)) return std::nullopt;
    return top;
  }

 private:
  bool fail(const std::string& what) {
    diags_.error(file_, line_, what);
    return false;
  }
  void skip() {
    // blanks and comments
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v' || c == '\0') {
        ++pos_;
      } else if (text_.compare(pos_, 2, "//") == 0) {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else if (text_.compare(pos_, 2, "/*") == 0) {
        pos_ += 2;
        while (pos_ < text_.size() && text_.compare(pos_, 2, "*/") != 0) line_ += text_[pos_++] == '\n';
        pos_ = std::min(text_.size(), pos_ + 2);
      } else {
        return;
      }
    }
  }
  bool at_end() {
    skip();
    return pos_ >= text_.size();
  }
  char peek() {
    skip();
    return pos_ < text_.size() ? text_[pos_] : '\0';
  }
  static bool word_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-' ||
           c == '+';
  }
  std::optional<std::string> word() {
    skip();
    const std::size_t from = pos_;
    word_begin_ = from;
    if (pos_ < text_.size() && text_[pos_] == '"') {  // a quoted string
      ++pos_;
      while (pos_ < text_.size() && text_[pos_] != '"' && text_[pos_] != '\n') ++pos_;
      if (pos_ >= text_.size() || text_[pos_] != '"') {
        fail("a string without its closing quote");
        return std::nullopt;
      }
      ++pos_;
      return std::string(text_.substr(from + 1, pos_ - from - 2));
    }
    while (pos_ < text_.size() && word_char(text_[pos_])) ++pos_;
    if (pos_ == from) {
      const char c = pos_ < text_.size() ? text_[pos_] : '\0';
      fail(c ? "unexpected '" + std::string(1, c) + "' (expected a name, a number, '{' or '[')"
             : "the file ends where a value should be");
      return std::nullopt;
    }
    return std::string(text_.substr(from, pos_ - from));
  }
  // `name = value;` up to '}' (inner) or the end (top level)
  bool entries(Value& record, int depth, bool inner) {
    for (;;) {
      const char c = peek();
      if (inner && c == '}') {
        ++pos_;
        return true;
      }
      if (!inner && at_end()) return true;
      if (inner && at_end()) return fail("the file ends inside a record ('}' missing)");
      const int line = line_;
      auto name = word();
      if (!name) return false;
      if (peek() != '=') return fail("'" + excerpt(*name) + "' is not followed by '='");
      ++pos_;
      Value v;
      if (!value(v, depth)) return false;
      if (peek() == ';') ++pos_;
      v.line = v.line ? v.line : line;
      record.fields.push_back(Field{std::move(*name), std::move(v)});
    }
  }
  bool value(Value& v, int depth) {
    if (depth >= kMaxDepth) return fail("records and arrays nested more than 64 deep");
    const char c = peek();
    v.line = line_;
    v.begin = pos_;
    if (c == '{') {
      ++pos_;
      v.kind = Value::Kind::record;
      const bool ok = entries(v, depth + 1, true);
      v.end = pos_;
      return ok;
    }
    if (c == '[') {
      ++pos_;
      v.kind = Value::Kind::array;
      if (peek() == ']') {
        v.end = ++pos_;
        return true;
      }
      for (;;) {
        Value item;
        if (!value(item, depth + 1)) return false;
        v.items.push_back(std::move(item));
        const char next = peek();
        ++pos_;
        if (next == ']') {
          v.end = pos_;
          return true;
        }
        if (next != ',') return fail(next ? "expected ',' or ']' in an array, not '" + std::string(1, next) + "'"
                                          : "the file ends inside an array (']' missing)");
        // a comma before the closing bracket, as B-Human's grammar allows
        if (peek() == ']') {
          v.end = ++pos_;
          return true;
        }
      }
    }
    auto w = word();
    if (!w) return false;
    v.kind = Value::Kind::word;
    v.word = std::move(*w);
    v.begin = word_begin_;
    v.end = pos_;
    return true;
  }

  std::string_view text_;
  const std::string& file_;
  Diagnostics& diags_;
  std::size_t pos_ = 0, word_begin_ = 0;
  int line_ = 1;
};

}  // namespace

std::optional<Value> parse_cfg(std::string_view text, const std::string& file, Diagnostics& diags) {
  Parser parser(text, file, diags);
  return parser.file();
}

std::optional<double> angle_of(const std::string& word) {
  std::string_view w = word;
  double scale = 1;
  if (w.ends_with("deg")) {
    scale = std::numbers::pi / 180;
    w.remove_suffix(3);
  } else if (w.ends_with("rad")) {
    w.remove_suffix(3);
  } else if (w.ends_with("pi")) {
    scale = std::numbers::pi;
    w.remove_suffix(2);
  }
  const auto v = parse_double(w);
  if (!v || !std::isfinite(*v)) return std::nullopt;
  if (*v == kIgnore || *v == kOff) return *v;  // the markers as written, not scaled
  return *v * scale;
}

const Value* keyframe_blocks(const Value& top, const std::string& file, Diagnostics& diags) {
  const Value* blocks = top.field("keyframeBlock");
  if (blocks && blocks->kind == Value::Kind::record) return blocks;
  diags.error(file, 0, "no keyframeBlock record: not a B-Human keyframeMotionEngine.cfg");
  return nullptr;
}

BlocksByName blocks_by_name(const Value& blocks) {
  BlocksByName by_name;
  for (const Field& b : blocks.fields) by_name.emplace(b.name, &b.value);
  return by_name;
}

std::vector<PlayedMotion> played_motions(const Value& top, const Value& blocks) {
  std::vector<PlayedMotion> played;
  if (const Value* motions = top.field("motions"); motions && motions->kind == Value::Kind::record) {
    for (const Field& m : motions->fields) {
      PlayedMotion p{m.name, {}, m.value.line};
      if (const Value* ks = m.value.field("keyframes"); ks && ks->kind == Value::Kind::array)
        for (const Value& id : ks->items)
          if (id.kind == Value::Kind::word) p.blocks.push_back(id.word);
      played.push_back(std::move(p));
    }
  } else {
    for (const Field& b : blocks.fields) played.push_back(PlayedMotion{b.name, {b.name}, b.value.line});
  }
  return played;
}

}  // namespace kme::detail::bhuman
