// kernel_copy_test.cpp - the executor carries KME's interpolation kernel verbatim.
//
// libkme/include/kme/interpolation/<name>.hpp holds each kind's arithmetic and the playhead between
// "// kernel:begin <name>" and "// kernel:end <name>"; executor.hpp must hold the same text (run
// `cmake -P tools/sync_executor_kernel.cmake` after editing the libkme headers). That the copies
// also compute the same values is checked by libkme's executor agreement test.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace {

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// the block between the marks, marks included; "" if absent
std::string block(const std::string& text, const std::string& name) {
  const std::string begin = "// kernel:begin " + name + "\n", end = "// kernel:end " + name + "\n";
  const auto b = text.find(begin), e = text.find(end);
  if (b == std::string::npos || e == std::string::npos || e < b) return "";
  return text.substr(b, e + end.size() - b);
}

TEST(KernelCopy, TheExecutorHoldsLibkmesKernelVerbatim) {
  const std::string root = KME_SOURCE_DIR;
  const std::string executor = read(root + "/executor/include/kme/executor.hpp");
  ASSERT_FALSE(executor.empty());
  for (const char* name : {"linear", "cubic", "minimum_jerk", "sine", "spline", "bezier", "playhead"}) {
    const std::string original = block(read(root + "/libkme/include/kme/interpolation/" + name + ".hpp"), name);
    ASSERT_FALSE(original.empty()) << name << ".hpp has no kernel block";
    EXPECT_EQ(block(executor, name), original)
        << "executor.hpp's copy of the " << name << " kernel differs: run cmake -P tools/sync_executor_kernel.cmake";
  }
}

}  // namespace
