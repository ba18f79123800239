#include "kme/behaviour_text.hpp"

#include <algorithm>
#include <filesystem>

namespace kme::behaviour_text {

namespace {

using exec::behaviour::Node;

const Node& at(const Tree& tree, int node) { return tree.nodes[static_cast<std::size_t>(node)]; }

bool is_node(const Tree& tree, int node) { return node > 0 && node < static_cast<int>(tree.nodes.size()); }

std::size_t indent_of(const std::vector<std::string>& lines, std::size_t line) {
  return line >= 1 && line <= lines.size() ? split_line(lines[line - 1]).indent : 0;
}

// the last line of a node's block: its own and its descendants' (preorder: they follow it, deeper)
std::size_t block_end(const Tree& tree, int node) {
  std::size_t j = static_cast<std::size_t>(node) + 1;
  while (j < tree.nodes.size() && tree.nodes[j].depth > at(tree, node).depth) ++j;
  return tree.nodes[j - 1].line;
}

// the indentation one level adds: the smallest a child has over its parent (2 when none tells)
std::size_t step_of(const Tree& tree, const std::vector<std::string>& lines) {
  std::size_t step = 0;
  for (std::size_t i = 1; i < tree.nodes.size(); ++i) {
    const int p = tree.nodes[i].parent;
    if (p <= 0) continue;
    const std::size_t c = indent_of(lines, tree.nodes[i].line), q = indent_of(lines, at(tree, p).line);
    if (c > q && (step == 0 || c - q < step)) step = c - q;
  }
  return step == 0 ? 2 : step;
}

// where a node's children sit: as its first child does, else one step in
std::size_t child_indent(const Tree& tree, const std::vector<std::string>& lines, int node) {
  const Node& n = at(tree, node);
  if (n.first_child > 0) return indent_of(lines, at(tree, n.first_child).line);
  if (node == 0) return 0;
  return indent_of(lines, n.line) + step_of(tree, lines);
}

// the sibling before a node (-1: it is the first)
int previous_sibling(const Tree& tree, int node) {
  int prev = -1;
  for (int c = at(tree, at(tree, node).parent).first_child; c >= 0 && c != node; c = at(tree, c).next_sibling) prev = c;
  return prev;
}

// lines [first, last] (1-based) shifted right (delta > 0) or left by up to -delta spaces
void reindent(std::vector<std::string>& lines, std::size_t first, std::size_t last, long delta) {
  for (std::size_t l = first; l <= last; ++l) {
    std::string& s = lines[l - 1];
    if (s.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (delta > 0) s.insert(0, static_cast<std::size_t>(delta), ' ');
    else s.erase(0, std::min(split_line(s).indent, static_cast<std::size_t>(-delta)));
  }
}

Edit refused(std::string why) {
  Edit e;
  e.error = std::move(why);
  return e;
}

// the new lines read again: the edit, or the reader's refusal
Edit finish(const std::vector<std::string>& lines, const std::string& source, std::size_t line) {
  Edit e;
  e.text = join_lines(lines);
  Read r = read(e.text, source);
  if (!r.ok) return refused(r.errors);
  e.ok = true;
  e.tree = std::move(r.tree);
  e.line = line;
  return e;
}

}  // namespace

std::vector<Kind> kinds() {
  return {Kind::motion, Kind::sequence, Kind::repeat, Kind::loop,  Kind::wait,      Kind::wait_until,
          Kind::choose, Kind::when,     Kind::otherwise, Kind::retry, Kind::stiffness, Kind::stop};
}

std::string kind_name(Kind kind) {
  switch (kind) {
    case Kind::motion: return "motion";
    case Kind::sequence: return "sequence";
    case Kind::repeat: return "repeat";
    case Kind::loop: return "loop";
    case Kind::wait: return "wait";
    case Kind::wait_until: return "wait until";
    case Kind::choose: return "choose";
    case Kind::when: return "when";
    case Kind::otherwise: return "otherwise";
    case Kind::retry: return "retry";
    case Kind::stiffness: return "stiffness";
    case Kind::stop: return "stop";
  }
  return "?";
}

std::vector<std::string> node_lines(Kind kind, std::size_t step, const std::string& motion) {
  const std::string s(step, ' ');
  switch (kind) {
    case Kind::motion: return {"motion " + motion};
    case Kind::sequence: return {"sequence"};
    case Kind::repeat: return {"repeat 2", s + "wait 1"};
    case Kind::loop: return {"loop", s + "wait 1"};
    case Kind::wait: return {"wait 1"};
    case Kind::wait_until: return {"wait until upright timeout 5"};
    case Kind::choose: return {"choose", s + "when upright", s + s + "wait 1", s + "otherwise", s + s + "wait 1"};
    case Kind::when: return {"when upright", s + "wait 1"};
    case Kind::otherwise: return {"otherwise", s + "wait 1"};
    case Kind::retry: return {"retry 1", s + "wait 1"};
    case Kind::stiffness: return {"stiffness 1"};
    case Kind::stop: return {"stop"};
  }
  return {};
}

Read read(std::string_view text, const std::string& source) {
  Read r;
  r.ok = exec::behaviour::parse(text, source, &r.tree, &r.errors);
  return r;
}

LineParts split_line(std::string_view line) {
  LineParts p;
  while (p.indent < line.size() && line[p.indent] == ' ') ++p.indent;
  const std::string_view rest = line.substr(p.indent);
  std::string_view content = rest.substr(0, std::min(rest.find('#'), rest.size()));
  while (!content.empty() && (content.back() == ' ' || content.back() == '\t' || content.back() == '\r')) content.remove_suffix(1);
  p.content = std::string(content);
  p.comment = std::string(rest.substr(content.size()));
  return p;
}

std::vector<std::string> lines_of(std::string_view text) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (true) {
    const std::size_t eol = text.find('\n', at);
    out.emplace_back(text.substr(at, eol == std::string_view::npos ? std::string_view::npos : eol - at));
    if (eol == std::string_view::npos) return out;
    at = eol + 1;
  }
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (std::size_t i = 0; i < lines.size(); ++i) out += (i ? "\n" : "") + lines[i];
  return out;
}

std::pair<std::string, std::string> split_keyword(const std::string& content) {
  const auto w = exec::behaviour::words(content);
  if (w.empty()) return {};
  const std::size_t n = w.size() >= 2 && w[0] == "wait" && w[1] == "until" ? 2 : 1;
  const std::size_t end = static_cast<std::size_t>(w[n - 1].data() + w[n - 1].size() - content.data());
  const std::size_t rest = content.find_first_not_of(" \t", end);
  return {std::string(n == 2 ? "wait until" : w[0]), rest == std::string::npos ? std::string() : content.substr(rest)};
}

Edit set_content(std::string_view text, const std::string& source, std::size_t line, const std::string& content) {
  auto lines = lines_of(text);
  if (line < 1 || line > lines.size()) return refused(source + ": no line " + std::to_string(line));
  std::string c = content;
  while (!c.empty() && (c.back() == ' ' || c.back() == '\t')) c.pop_back();
  c.erase(0, std::min(c.find_first_not_of(" \t"), c.size()));
  if (c.empty()) return refused(source + ":" + std::to_string(line) + ": empty: delete the node instead");
  if (c.find_first_of("#\n\r") != std::string::npos)
    return refused(source + ":" + std::to_string(line) + ": a node is one line without '#' (that begins a comment)");
  const LineParts p = split_line(lines[line - 1]);
  if (p.content.empty()) return refused(source + ":" + std::to_string(line) + ": holds no node (a comment or a blank line)");
  lines[line - 1] = std::string(p.indent, ' ') + c + p.comment;
  return finish(lines, source, line);
}

Edit insert(std::string_view text, const std::string& source, const Tree& tree, int anchor, Place place, Kind kind,
            const std::string& motion) {
  auto lines = lines_of(text);
  if (anchor < 0 || anchor >= static_cast<int>(tree.nodes.size())) return refused("no such node");
  if (place == Place::after && anchor == 0) return refused("the top level has no node after it: add at the top level");
  // after the anchor's block, at its indentation or its children's
  const std::size_t after = anchor == 0 ? tree.nodes.back().line : block_end(tree, anchor);
  const std::size_t indent = place == Place::after ? indent_of(lines, at(tree, anchor).line) : child_indent(tree, lines, anchor);
  std::vector<std::string> added;
  for (const auto& l : node_lines(kind, step_of(tree, lines), motion)) added.push_back(std::string(indent, ' ') + l);
  lines.insert(lines.begin() + static_cast<long>(std::min(after, lines.size())), added.begin(), added.end());
  return finish(lines, source, after + 1);
}

Edit remove(std::string_view text, const std::string& source, const Tree& tree, int node) {
  if (!is_node(tree, node)) return refused("no such node");
  auto lines = lines_of(text);
  const std::size_t first = at(tree, node).line, last = block_end(tree, node);
  lines.erase(lines.begin() + static_cast<long>(first - 1), lines.begin() + static_cast<long>(last));
  return finish(lines, source, first);
}

Edit move(std::string_view text, const std::string& source, const Tree& tree, int node, int direction) {
  if (!is_node(tree, node)) return refused("no such node");
  // moving down is moving the next sibling up
  int upper = previous_sibling(tree, node), lower = node;
  if (direction > 0) upper = node, lower = at(tree, node).next_sibling;
  if (upper < 0) return refused("it is the first node at its level already");
  if (lower < 0) return refused("it is the last node at its level already");
  auto lines = lines_of(text);
  const std::size_t a0 = at(tree, upper).line, a1 = block_end(tree, upper);
  const std::size_t b0 = at(tree, lower).line, b1 = block_end(tree, lower);
  // upper block, what lies between (comments), lower block -> lower, between, upper
  std::vector<std::string> out(lines.begin(), lines.begin() + static_cast<long>(a0 - 1));
  out.insert(out.end(), lines.begin() + static_cast<long>(b0 - 1), lines.begin() + static_cast<long>(b1));
  out.insert(out.end(), lines.begin() + static_cast<long>(a1), lines.begin() + static_cast<long>(b0 - 1));
  out.insert(out.end(), lines.begin() + static_cast<long>(a0 - 1), lines.begin() + static_cast<long>(a1));
  out.insert(out.end(), lines.begin() + static_cast<long>(b1), lines.end());
  return finish(out, source, direction > 0 ? a0 + (b1 - a1) : a0);
}

Edit indent(std::string_view text, const std::string& source, const Tree& tree, int node) {
  if (!is_node(tree, node)) return refused("no such node");
  const int prev = previous_sibling(tree, node);
  if (prev < 0) return refused("no node above it at its level to go under");
  auto lines = lines_of(text);
  const Node& n = at(tree, node);
  const long delta = static_cast<long>(child_indent(tree, lines, prev)) - static_cast<long>(indent_of(lines, n.line));
  reindent(lines, n.line, block_end(tree, node), delta);
  return finish(lines, source, n.line);
}

Edit outdent(std::string_view text, const std::string& source, const Tree& tree, int node) {
  if (!is_node(tree, node)) return refused("no such node");
  const int parent = at(tree, node).parent;
  if (parent <= 0) return refused("it is at the top level already");
  auto lines = lines_of(text);
  const std::size_t first = at(tree, node).line, last = block_end(tree, node), size = last - first + 1;
  std::vector<std::string> block(lines.begin() + static_cast<long>(first - 1), lines.begin() + static_cast<long>(last));
  const long delta = static_cast<long>(indent_of(lines, at(tree, parent).line)) - static_cast<long>(indent_of(lines, first));
  // out of the parent's block, then back right after it, at the parent's indentation
  const std::size_t parent_end = block_end(tree, parent);
  lines.erase(lines.begin() + static_cast<long>(first - 1), lines.begin() + static_cast<long>(last));
  const std::size_t to = parent_end - size;  // lines before the block's new place
  lines.insert(lines.begin() + static_cast<long>(to), block.begin(), block.end());
  reindent(lines, to + 1, to + size, delta);
  return finish(lines, source, to + 1);
}

Edit add_condition(std::string_view text, const std::string& source, const Tree& tree, const std::string& test) {
  auto lines = lines_of(text);
  std::string name;
  for (int i = 1; name.empty(); ++i) {
    const std::string c = "c" + std::to_string(i);
    if (std::find(tree.condition_names.begin(), tree.condition_names.end(), c) == tree.condition_names.end()) name = c;
  }
  // after the last named condition, else just before the first node
  const std::size_t named = tree.condition_names.size();
  const std::size_t after = named > 0 ? tree.conditions[named - 1].line : tree.nodes.size() > 1 ? tree.nodes[1].line - 1 : lines.size();
  lines.insert(lines.begin() + static_cast<long>(after), "condition " + name + ": " + test);
  return finish(lines, source, after + 1);
}

Edit remove_condition(std::string_view text, const std::string& source, const Tree& tree, int condition) {
  if (condition < 0 || condition >= static_cast<int>(tree.condition_names.size())) return refused("no such condition");
  auto lines = lines_of(text);
  const std::size_t line = tree.conditions[static_cast<std::size_t>(condition)].line;
  lines.erase(lines.begin() + static_cast<long>(line - 1));
  return finish(lines, source, line);
}

Edit rebase_motions(std::string_view text, const std::string& source, const Tree& tree, const std::string& from,
                    const std::string& to) {
  namespace fs = std::filesystem;
  auto lines = lines_of(text);
  std::error_code ec;
  const fs::path base = fs::absolute(from, ec), target = fs::absolute(to, ec);
  for (const auto& n : tree.nodes) {
    if (n.op != exec::behaviour::Op::motion || fs::path(n.motion).is_absolute()) continue;
    const fs::path file = (base / n.motion).lexically_normal();
    fs::path written = file.lexically_relative(target);
    if (written.empty()) written = file;
    // the line's file replaced, what follows it (speed) kept
    LineParts p = split_line(lines[n.line - 1]);
    const auto [keyword, rest] = split_keyword(p.content);
    const std::size_t end = rest.find_first_of(" \t");
    p.content = keyword + " " + written.generic_string() + (end == std::string::npos ? std::string() : rest.substr(end));
    lines[n.line - 1] = std::string(p.indent, ' ') + p.content + p.comment;
  }
  return finish(lines, source, 0);
}

}  // namespace kme::behaviour_text
