// kme/behaviour_text.hpp: a behaviour's text edited node by node, every result read by the one reader;
// an edit and its reverse give back the very text (comments, blank lines, "45deg" as written).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/behaviour_text.hpp"
#include "test_util.hpp"

namespace kme {
namespace {

namespace bt = behaviour_text;
using ::testing::HasSubstr;

std::string get_up() { return test::read_text(std::string(KME_DATA_DIR) + "/behaviours/get-up.kbeh"); }

// the node on a line (-1: none)
int node_at(const bt::Tree& tree, std::size_t line) {
  for (std::size_t i = 1; i < tree.nodes.size(); ++i)
    if (tree.nodes[i].line == line) return static_cast<int>(i);
  return -1;
}

bt::Tree tree_of(const std::string& text) {
  auto r = bt::read(text, "t.kbeh");
  EXPECT_TRUE(r.ok) << r.errors;
  return r.tree;
}

TEST(BehaviourText, LinesJoinBackToTheSameText) {
  for (const std::string& text : {std::string(), std::string("a\n"), std::string("a\r\n\nb"), get_up()})
    EXPECT_EQ(bt::join_lines(bt::lines_of(text)), text);
  const auto p = bt::split_line("    motion a.kmotion speed 2   # fast");
  EXPECT_EQ(p.indent, 4u);
  EXPECT_EQ(p.content, "motion a.kmotion speed 2");
  EXPECT_EQ(p.comment, "   # fast");
  EXPECT_EQ(bt::split_keyword("wait until  upright within 20deg"), (std::pair<std::string, std::string>{"wait until", "upright within 20deg"}));
  EXPECT_EQ(bt::split_keyword("otherwise"), (std::pair<std::string, std::string>{"otherwise", ""}));
}

// a line rewritten keeps its indentation and comment; one the reader refuses is refused with its message
TEST(BehaviourText, ContentIsReadByTheOneReader) {
  const std::string text = get_up();
  const auto e = bt::set_content(text, "get-up.kbeh", 15, "wait 0.75");
  ASSERT_TRUE(e.ok) << e.error;
  EXPECT_THAT(e.text, HasSubstr("      # on a side or upright already: let it settle, then look again\n      wait 0.75\n"));
  EXPECT_EQ(bt::set_content(e.text, "get-up.kbeh", 15, "wait 0.5").text, text);
  const auto same = bt::set_content(text, "get-up.kbeh", 16, "wait until upright within 20deg timeout 2");
  EXPECT_EQ(same.text, text);
  const auto bad = bt::set_content(text, "get-up.kbeh", 16, "wait until uprigth timeout 2");
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.error, "get-up.kbeh:16: no condition named 'uprigth' (define it with 'condition uprigth: ...')");
  EXPECT_THAT(bt::set_content(text, "get-up.kbeh", 5, "condition on-back: lying face-sideways").error,
              HasSubstr("get-up.kbeh:5: lying 'face-sideways': expected face-up"));
  EXPECT_THAT(bt::set_content(text, "get-up.kbeh", 15, "wait 1 # x").error, HasSubstr("without '#'"));
}

// every kind added at the top level reads (when and otherwise only under choose); removed again, the text is back
TEST(BehaviourText, EveryKindIsWrittenSoThatItReads) {
  const std::string text = get_up();
  const auto tree = tree_of(text);
  for (auto kind : bt::kinds()) {
    const auto e = bt::insert(text, "get-up.kbeh", tree, 0, bt::Place::child, kind, "../motions/bow.kmotion");
    if (kind == bt::Kind::when || kind == bt::Kind::otherwise) {
      EXPECT_THAT(e.error, HasSubstr("belongs under 'choose'")) << bt::kind_name(kind);
      continue;
    }
    ASSERT_TRUE(e.ok) << bt::kind_name(kind) << ": " << e.error;
    EXPECT_EQ(e.line, 17u);
    const int added = node_at(e.tree, e.line);
    ASSERT_GT(added, 0);
    EXPECT_EQ(e.tree.nodes[static_cast<std::size_t>(added)].depth, 0);
    EXPECT_EQ(bt::remove(e.text, "get-up.kbeh", e.tree, added).text, text) << bt::kind_name(kind);
  }
  // a branch of choose after "when on-back", a motion under "when on-front"
  const auto branch = bt::insert(text, "get-up.kbeh", tree, node_at(tree, 9), bt::Place::after, bt::Kind::when);
  ASSERT_TRUE(branch.ok) << branch.error;
  EXPECT_THAT(branch.text, HasSubstr("      motion ../motions/stand-up-from-back.kmotion\n    when upright\n      wait 1\n    when on-front"));
  const auto child = bt::insert(text, "get-up.kbeh", tree, node_at(tree, 11), bt::Place::child, bt::Kind::stop);
  ASSERT_TRUE(child.ok) << child.error;
  EXPECT_THAT(child.text, HasSubstr("stand-up-from-front.kmotion\n      stop\n    otherwise"));
  // under a motion: refused by the reader
  EXPECT_THAT(bt::insert(text, "get-up.kbeh", tree, node_at(tree, 10), bt::Place::child, bt::Kind::stop).error,
              HasSubstr("get-up.kbeh:11: 'motion' (line 10) takes no nodes under it"));
}

// a node moved up and down again, indented and outdented again: the same text
TEST(BehaviourText, MovesAndTheirReversesGiveBackTheText) {
  const std::string text = get_up();
  const auto tree = tree_of(text);
  // "when on-front" up, above "when on-back" (the comment between blocks stays between them)
  const auto up = bt::move(text, "get-up.kbeh", tree, node_at(tree, 11), -1);
  ASSERT_TRUE(up.ok) << up.error;
  EXPECT_EQ(up.line, 9u);
  EXPECT_THAT(up.text, HasSubstr("  choose\n    when on-front\n      motion ../motions/stand-up-from-front.kmotion\n    when on-back\n"));
  const auto down = bt::move(up.text, "get-up.kbeh", up.tree, node_at(up.tree, 9), +1);
  ASSERT_TRUE(down.ok) << down.error;
  EXPECT_EQ(down.line, 11u);
  EXPECT_EQ(down.text, text);
  EXPECT_THAT(bt::move(text, "get-up.kbeh", tree, node_at(tree, 9), -1).error, HasSubstr("first"));
  EXPECT_THAT(bt::move(text, "get-up.kbeh", tree, node_at(tree, 16), +1).error, HasSubstr("last"));
  // the last wait into a sequence above it, and out again
  const std::string seq = "kme-behaviour 1\nsequence\n  wait 1\n  # the pause\nwait 2  # two\nstop\n";
  const auto s = tree_of(seq);
  const auto in = bt::indent(seq, "t.kbeh", s, node_at(s, 5));
  ASSERT_TRUE(in.ok) << in.error;
  EXPECT_EQ(in.text, "kme-behaviour 1\nsequence\n  wait 1\n  # the pause\n  wait 2  # two\nstop\n");
  EXPECT_EQ(in.tree.nodes[static_cast<std::size_t>(node_at(in.tree, 5))].depth, 1);
  const auto out = bt::outdent(in.text, "t.kbeh", in.tree, node_at(in.tree, 5));
  ASSERT_TRUE(out.ok) << out.error;
  EXPECT_EQ(out.text, seq);
  // outdenting the first of two children: it goes after its parent, the other stays under it
  const auto first = bt::outdent(seq, "t.kbeh", s, node_at(s, 3));
  ASSERT_TRUE(first.ok) << first.error;
  EXPECT_EQ(first.text, "kme-behaviour 1\nsequence\nwait 1\n  # the pause\nwait 2  # two\nstop\n");
  EXPECT_THAT(bt::outdent(seq, "t.kbeh", s, node_at(s, 2)).error, HasSubstr("top level"));
  EXPECT_THAT(bt::indent(seq, "t.kbeh", s, node_at(s, 2)).error, HasSubstr("no node above"));
}

// removing what a container needs is refused by the reader; named conditions added and removed
TEST(BehaviourText, RemovalsAndConditions) {
  const std::string text = get_up();
  const auto tree = tree_of(text);
  EXPECT_THAT(bt::remove(text, "get-up.kbeh", tree, node_at(tree, 7)).error, HasSubstr("the behaviour has no nodes"));
  const auto gone = bt::remove(text, "get-up.kbeh", tree, node_at(tree, 13));
  ASSERT_TRUE(gone.ok) << gone.error;
  EXPECT_THAT(gone.text, HasSubstr("stand-up-from-front.kmotion\n  wait until"));
  const auto c = bt::add_condition(text, "get-up.kbeh", tree);
  ASSERT_TRUE(c.ok) << c.error;
  EXPECT_EQ(c.line, 7u);
  EXPECT_EQ(bt::lines_of(c.text)[6], "condition c1: upright");
  EXPECT_EQ(c.tree.condition_names.size(), 3u);
  EXPECT_EQ(bt::remove_condition(c.text, "get-up.kbeh", c.tree, 2).text, text);
  EXPECT_THAT(bt::remove_condition(text, "get-up.kbeh", tree, 0).error, HasSubstr("no condition named 'on-back'"));
}

// saved one folder up: the motions are written so that they name the same files
TEST(BehaviourText, MotionPathsFollowTheBehaviourToAnotherFolder) {
  const std::string text = "kme-behaviour 1\nmotion ../motions/a.kmotion speed 2  # fast\n  \nmotion /abs/b.kmotion\n";
  const auto tree = tree_of(text);
  const auto e = bt::rebase_motions(text, "t.kbeh", tree, "/x/data/behaviours", "/x/data");
  ASSERT_TRUE(e.ok) << e.error;
  EXPECT_EQ(e.text, "kme-behaviour 1\nmotion motions/a.kmotion speed 2  # fast\n  \nmotion /abs/b.kmotion\n");
  EXPECT_EQ(bt::rebase_motions(e.text, "t.kbeh", e.tree, "/x/data", "/x/data/behaviours").text, text);
  EXPECT_EQ(bt::rebase_motions(text, "t.kbeh", tree, "/x/data/behaviours", "/x/data/behaviours").text, text);
}

}  // namespace
}  // namespace kme
