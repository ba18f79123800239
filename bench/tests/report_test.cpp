// What every benchmark section says about the code it measured: publish_section writes the
// section between its markers with the commit of the repository the file is in.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "report.hpp"

namespace fs = std::filesystem;

namespace {
std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const char* name) {
  const fs::path d = fs::temp_directory_path() / (std::string("kme-report-test-") + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int run(const std::string& command) { return std::system(command.c_str()); }
}  // namespace

TEST(PublishSection, aSectionRecordsTheCommitItMeasuredAfterItsDate) {
  const fs::path repo = fresh_dir("git");
  const std::string git = "git -C '" + repo.string() + "' -c user.name=t -c user.email=t@t ";
  ASSERT_EQ(run(git + "init -q"), 0);
  const fs::path docs = repo / "docs" / "benchmarks.md";
  fs::create_directories(docs.parent_path());
  std::ofstream(docs) << "# Benchmarks\n";
  ASSERT_EQ(run(git + "add -A && " + git + "commit -qm one"), 0);
  const std::string head = [&] {
    const fs::path out = repo / "head.txt";
    run(git + "rev-parse --short=10 HEAD > '" + out.string() + "'");
    std::string h = read_all(out);
    fs::remove(out);
    return h.substr(0, h.find('\n'));
  }();
  ASSERT_EQ(head.size(), 10u);

  ASSERT_TRUE(kme::bench::publish_section("test", docs.string(), "x", "## X\n\n- date: 2026-12-24\n- machine: m\n\n| a |\n"));
  const std::string text = read_all(docs);
  EXPECT_NE(text.find("- date: 2026-12-24\n- commit: `" + head + "`\n- machine: m\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("uncommitted"), std::string::npos) << text;

  // a path inside the clone is written as from its top (a reader's clone is elsewhere)
  ASSERT_TRUE(kme::bench::publish_section("test", docs.string(), "y", "## Y\n\n- command: `" + (repo / "build/bin/b").string() + " --write " + docs.string() + "`\n"));
  EXPECT_NE(read_all(docs).find("- command: `build/bin/b --write docs/benchmarks.md`\n"), std::string::npos) << read_all(docs);

  // the file itself changed the tree: the next run says so
  ASSERT_TRUE(kme::bench::publish_section("test", docs.string(), "x", "## X\n\n- date: 2026-12-25\n"));
  EXPECT_NE(read_all(docs).find("- commit: `" + head + "` with uncommitted changes\n"), std::string::npos) << read_all(docs);
  fs::remove_all(repo);
}

TEST(PublishSection, outsideARepositoryThereIsNoCommitLine) {
  const fs::path dir = fresh_dir("plain");
  const fs::path file = dir / "benchmarks.md";
  ASSERT_TRUE(kme::bench::publish_section("test", file.string(), "x", "## X\n\n- date: 2026-12-24\n"));
  const std::string text = read_all(file);
  EXPECT_NE(text.find("- date: 2026-12-24\n"), std::string::npos);
  EXPECT_EQ(text.find("- commit:"), std::string::npos) << text;
  fs::remove_all(dir);
}
