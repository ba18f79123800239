// Edits of a behaviour's text (.kbeh, docs/formats.md "Behaviours") node by node, for the editor's
// Behaviour view. The text stays the truth: an edit changes whole lines of it (comments, blank
// lines and what is written as "45deg" stay as they were), and every result is read again by the
// one reader (kme::exec::behaviour::parse); what it refuses is refused with its message and the
// text given back unchanged. Writing a node is writing its line: a kind's first line and the
// children a container needs to read (a `repeat` holds a `wait 1` until it holds something else).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "kme/executor.hpp"

namespace kme::behaviour_text {

using Tree = exec::behaviour::Tree;

// what can be added
enum class Kind { motion, sequence, repeat, loop, wait, wait_until, choose, when, otherwise, retry, stiffness, stop };
std::vector<Kind> kinds();
std::string kind_name(Kind kind);  // "wait until", "otherwise", …
// the lines a new node of this kind is written as, indented by `step` per level below the first;
// `motion`: the motion node's file
std::vector<std::string> node_lines(Kind kind, std::size_t step, const std::string& motion = "motion.kmotion");

// a text read by the one reader: ok with its tree, or its errors ("source:line: reason", one a line)
struct Read {
  bool ok = false;
  Tree tree;
  std::string errors;
};
Read read(std::string_view text, const std::string& source);

// an edit's outcome: ok with the new text and its tree, and the line the edited node (or condition)
// is on now (1-based; 0 when it is gone); else error and the text unchanged
struct Edit {
  bool ok = false;
  std::string text;
  Tree tree;
  std::size_t line = 0;
  std::string error;
};

// one line's parts: its indentation, what the reader reads, and the comment with the blanks before it
struct LineParts {
  std::size_t indent = 0;
  std::string content;
  std::string comment;
};
LineParts split_line(std::string_view line);
// the text's lines (split at '\n'; joined back with '\n' it is the same text)
std::vector<std::string> lines_of(std::string_view text);
std::string join_lines(const std::vector<std::string>& lines);
// a node's content split into its keyword ("motion", "wait until", "otherwise") and the rest
std::pair<std::string, std::string> split_keyword(const std::string& content);

// where an added node goes: as the anchor's last child (anchor 0: the top level), or right after it
enum class Place { child, after };

// each edit takes the text and its tree (as read); source names the text in the reader's messages
Edit set_content(std::string_view text, const std::string& source, std::size_t line, const std::string& content);
Edit insert(std::string_view text, const std::string& source, const Tree& tree, int anchor, Place place, Kind kind,
            const std::string& motion = "motion.kmotion");
Edit remove(std::string_view text, const std::string& source, const Tree& tree, int node);
// among its siblings: one up (direction < 0) or one down
Edit move(std::string_view text, const std::string& source, const Tree& tree, int node, int direction);
// into the sibling above, as its last child
Edit indent(std::string_view text, const std::string& source, const Tree& tree, int node);
// out of its parent, right after it
Edit outdent(std::string_view text, const std::string& source, const Tree& tree, int node);
// a named condition: added after the last one (named c1, c2, … the first free), or removed
Edit add_condition(std::string_view text, const std::string& source, const Tree& tree, const std::string& test = "upright");
Edit remove_condition(std::string_view text, const std::string& source, const Tree& tree, int condition);
// the behaviour saved in another folder: each motion file written relative to `from` (the folder
// it was in) rewritten relative to `to`, so that it names the same file; absolute ones stay
Edit rebase_motions(std::string_view text, const std::string& source, const Tree& tree, const std::string& from,
                    const std::string& to);

}  // namespace kme::behaviour_text
