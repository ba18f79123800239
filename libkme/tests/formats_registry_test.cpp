// The registry is the one list of formats: every format registered once, found by its name,
// aliases and extensions, and no other source file lists formats or extensions.
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "kme/formats/format_registry.hpp"

namespace kme {
namespace {

namespace fs = std::filesystem;

TEST(FormatRegistry, EveryFormatIsFoundByItsNamesAndExtensions) {
  const auto& registry = motion_format_registry();
  ASSERT_FALSE(registry.all().empty());
  for (const auto& codec : registry.all()) {
    const MotionFormatInfo& info = codec->info();
    EXPECT_EQ(registry.find(info.name), codec.get()) << info.name;
    for (const auto& alias : info.aliases) EXPECT_EQ(registry.find(alias), codec.get()) << alias;
    ASSERT_FALSE(info.extensions.empty()) << info.name;
    for (const auto& e : info.extensions) {
      EXPECT_EQ(registry.for_path("dir/file" + e), codec.get()) << e;
      std::string upper = e;
      for (auto& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      EXPECT_EQ(registry.for_path("FILE" + upper), codec.get()) << upper;
    }
    EXPECT_FALSE(info.title.empty()) << info.name;
    EXPECT_FALSE(info.robots.empty()) << info.name;
    EXPECT_EQ(info.format, MotionFormat(info.name));
  }
  EXPECT_EQ(registry.find("no-such-format"), nullptr);
  EXPECT_EQ(registry.for_path("notes.txt"), nullptr);
  EXPECT_EQ(registry.for_path("no-extension"), nullptr);
}

class Dummy final : public MotionFormatCodec {
 public:
  explicit Dummy(std::string name, std::string ext) {
    info_.name = std::move(name);
    info_.extensions = {std::move(ext)};
    info_.format = MotionFormat(info_.name);
  }
  const MotionFormatInfo& info() const override { return info_; }
  MotionReadResult read(std::string_view, const std::string&, const RobotDescription*,
                        const MotionReadOptions&) const override {
    return {};
  }

 private:
  MotionFormatInfo info_;
};

TEST(FormatRegistry, ANameOrExtensionTakenTwiceIsRefusedAndReadOnlyFormatsRefuseToWrite) {
  MotionFormatRegistry r;
  EXPECT_TRUE(r.add(std::make_unique<Dummy>("one", ".one")));
  EXPECT_FALSE(r.add(std::make_unique<Dummy>("one", ".two")));
  EXPECT_FALSE(r.add(std::make_unique<Dummy>("two", ".one")));
  EXPECT_FALSE(r.add(nullptr));
  EXPECT_EQ(r.all().size(), 1u);
  const auto written = r.find("one")->write(Motion{}, nullptr);
  EXPECT_TRUE(written.diagnostics.has_errors());
  EXPECT_THAT(written.diagnostics.first_error(), ::testing::HasSubstr("does not write them"));
}

// every string literal of the file that names two or more of the registered extensions: a list
// of formats written by hand, which the registry should give
std::vector<std::string> lists_of_formats(const fs::path& file, const std::set<std::string>& extensions) {
  std::vector<std::string> out;
  std::ifstream in(file);
  std::string line;
  int number = 0;
  static const std::regex literal(R"("(?:[^"\\]|\\.)*")");
  static const std::regex extension(R"(\.([A-Za-z0-9]+)\b)");
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t") != std::string::npos && line.compare(line.find_first_not_of(" \t"), 2, "//") == 0)
      continue;  // a comment
    for (auto it = std::sregex_iterator(line.begin(), line.end(), literal); it != std::sregex_iterator(); ++it) {
      const std::string text = it->str();
      std::set<std::string> named;
      for (auto e = std::sregex_iterator(text.begin(), text.end(), extension); e != std::sregex_iterator(); ++e)
        if (extensions.count("." + (*e)[1].str())) named.insert((*e)[1].str());
      if (named.size() >= 2) out.push_back(file.string() + ":" + std::to_string(number) + ": " + text);
    }
  }
  return out;
}

TEST(FormatRegistry, NoOtherSourceFileListsFormats) {
  std::set<std::string> extensions;
  for (const auto& codec : motion_format_registry().all())
    for (const auto& e : codec->info().extensions) extensions.insert(e);
  const fs::path root = KME_SOURCE_ROOT;
  std::vector<std::string> found;
  std::size_t scanned = 0;
  for (const char* layer : {"libkme", "body", "sim", "server", "client", "analysis", "cli", "editor", "executor"}) {
    for (const auto& entry : fs::recursive_directory_iterator(root / layer)) {
      const fs::path& p = entry.path();
      const std::string s = p.string();
      if (!entry.is_regular_file() || (p.extension() != ".cpp" && p.extension() != ".hpp")) continue;
      // the formats' own files, and tests (which name formats to test them)
      if (s.find("/src/formats/") != std::string::npos || s.find("/tests/") != std::string::npos) continue;
      ++scanned;
      for (auto& hit : lists_of_formats(p, extensions)) found.push_back(std::move(hit));
    }
  }
  EXPECT_GT(scanned, 50u);
  EXPECT_TRUE(found.empty()) << "lists of formats outside the registry (ask motion_formats() instead):\n"
                             << ::testing::PrintToString(found);
}

}  // namespace
}  // namespace kme
