// executor_alloc_test.cpp - start() and tick() never touch the heap.
//
// this file replaces the global operator new and delete (for the whole test program) with
// versions that count every allocation.
#include "kme/executor.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include "fixture.hpp"

namespace {

std::atomic<long> g_allocations{0};

// plain and aligned allocation that count, and report failure like the standard ones
void* counted_alloc(std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}

void* counted_aligned_alloc(std::size_t size, std::align_val_t align) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(align) < sizeof(void*)
                            ? sizeof(void*)
                            : static_cast<std::size_t>(align);
  const std::size_t rounded = (size == 0 ? a : (size + a - 1) / a * a);
  return std::aligned_alloc(a, rounded);
}

void* throw_if_null(void* p) {
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

// the usual, array, nothrow, aligned and sized overloads
void* operator new(std::size_t size) { return throw_if_null(counted_alloc(size)); }
void* operator new[](std::size_t size) { return throw_if_null(counted_alloc(size)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_alloc(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return counted_alloc(size);
}
void* operator new(std::size_t size, std::align_val_t align) {
  return throw_if_null(counted_aligned_alloc(size, align));
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return throw_if_null(counted_aligned_alloc(size, align));
}
void* operator new(std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return counted_aligned_alloc(size, align);
}
void* operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return counted_aligned_alloc(size, align);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}

namespace kme::exec {
namespace {

long allocations() { return g_allocations.load(std::memory_order_relaxed); }

// an over-aligned type, to reach the aligned overloads
struct alignas(64) Wide {
  double v[8];
};

TEST(ExecutorAllocation, TheCounterSeesEveryKindOfAllocation) {
  // plain, array, nothrow and aligned new, and a growing vector
  const long before = allocations();
  int* volatile one = new int(1);
  int* volatile many = new int[8];
  int* volatile quiet = new (std::nothrow) int(2);
  Wide* volatile wide = new Wide();
  std::vector<double> grown;
  grown.push_back(1.0);
  const long counted = allocations() - before;
  delete one;
  delete[] many;
  delete quiet;
  delete wide;
  EXPECT_GE(counted, 5);
}

TEST(ExecutorAllocation, LoadingAllocates) {
  // loading is allowed to allocate, and does
  Executor ex(22);
  std::string err;
  const std::string text = test::synthetic_motion(22, 20);
  const long before = allocations();
  ASSERT_TRUE(ex.load_text("m", text, &err)) << err;
  EXPECT_GT(allocations() - before, 0);
}

TEST(ExecutorAllocation, StartAndThousandsOfTicksDoNotAllocate) {
  // motions of several lengths, loaded up front; names too long for the short-string buffer,
  // so a std::string temporary made for a lookup would show as an allocation
  Executor ex(22);
  std::string err;
  ASSERT_TRUE(ex.load_text("long motion, forty poses", test::synthetic_motion(22, 40), &err));
  ASSERT_TRUE(ex.load_text("short motion, three poses", test::synthetic_motion(22, 3), &err));
  ASSERT_TRUE(ex.load_text("middle motion, twelve poses", test::synthetic_motion(22, 12), &err));
  std::vector<double> pose(22, 0.1), out(22, 0.0);
  const std::string by_string = "middle motion, twelve poses";
  const std::size_t by_index = ex.find("short motion, three poses");
  int started = 0, finished = 0, ticks = 0;

  // start by literal, std::string, string_view and index, tick through, fail some starts
  const long before = allocations();
  for (int round = 0; round < 40; ++round) {
    bool ok = false;
    switch (round % 4) {
      case 0: ok = ex.start("long motion, forty poses", 1.0 + 0.1 * round, pose.data()); break;
      case 1: ok = ex.start(by_string, 0.5, pose.data()); break;
      case 2: ok = ex.start(std::string_view("short motion, three poses"), 2.0, pose.data()); break;
      default: ok = ex.start(by_index, 1.0, out.data()); break;
    }
    started += ok ? 1 : 0;
    while (ex.tick(0.01, out.data())) ++ticks;
    finished += ex.running() ? 0 : 1;
    ex.tick(0.01, out.data());
    ex.start("no such motion with a long name", 1.0, pose.data());
    ex.start("long motion, forty poses", -1.0, pose.data());
    ex.start("long motion, forty poses", 1.0, nullptr);
    ex.stop();
    ex.tick(0.01, out.data());
  }
  const long counted = allocations() - before;

  // everything ran, nothing was allocated
  EXPECT_EQ(started, 40);
  EXPECT_EQ(finished, 40);
  EXPECT_GT(ticks, 5000);
  EXPECT_EQ(counted, 0);
}

TEST(ExecutorAllocation, LegacySamplesRunWithoutAllocating) {
  Executor ex(test::kLegacyJoints);
  std::string err;
  for (const char* file : test::kLegacyFiles) {
    ASSERT_TRUE(ex.load_file(file, test::legacy_path(file), &err)) << err;
  }
  std::vector<double> pose(test::kLegacyJoints, 0.0), out(test::kLegacyJoints, 0.0);

  // each sample at a few scales
  int ticks = 0;
  const long before = allocations();
  for (const char* file : test::kLegacyFiles) {
    for (double scale : {0.7, 1.0, 1.5}) {
      ex.start(file, scale, pose.data());
      while (ex.tick(0.01, out.data())) ++ticks;
    }
  }
  const long counted = allocations() - before;
  EXPECT_GT(ticks, 2000);
  EXPECT_EQ(counted, 0);
}

TEST(ExecutorAllocation, BehaviourStartAndTicksDoNotAllocate) {
  // a get-up that chooses on the IMU, retries, loops and waits; loaded up front
  Executor ex(22);
  std::string err;
  ASSERT_TRUE(ex.load_text("getup-back", test::synthetic_motion(22, 12), &err)) << err;
  ASSERT_TRUE(ex.load_text("getup-front", test::synthetic_motion(22, 5), &err)) << err;
  BehaviourPlayer player;
  const std::string text =
      "kme-behaviour 1\ncondition on-back: lying face-up\nloop\n  retry 2\n    choose\n      when on-back\n"
      "        motion getup-back.kmotion speed 2\n      otherwise\n        motion getup-front.kmotion\n"
      "    wait until upright timeout 0.5\n  stiffness 0.8\n  wait 0.1\n";
  ASSERT_TRUE(player.load_text(text, "getup.kbeh", ex, &err)) << err;
  std::vector<double> pose(22, 0.1), out(22, 0.0);
  Sensors s;
  s.joints = pose.data();
  const long before = allocations();
  for (int round = 0; round < 3; ++round) {
    ASSERT_TRUE(player.start(pose.data()));
    for (int k = 0; k < 5000; ++k) {
      s.torso_roll = 0;
      s.torso_pitch = (k / 300) % 2 ? -1.5 : 0.0;
      player.tick(0.01, s, out.data());
    }
  }
  EXPECT_EQ(allocations() - before, 0);
}

}  // namespace
}  // namespace kme::exec
