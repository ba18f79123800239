// Global operator new and delete replaced to count the calls of one watched thread (a control
// loop's), for the tests that the loop never allocates. Include this header in exactly one
// translation unit of a test program: it defines the replacements (which may not be inline).
// Every form that allocates with malloc is replaced, the nothrow ones too, so every block freed
// here was allocated here (ASan checks the pairing); ThreadSanitizer replaces them itself.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <thread>

namespace kme::testing {

struct AllocationCounter {
  std::atomic<std::thread::id> watched{};
  std::atomic<long> news{0}, deletes{0};

  // count the calls of thread id from now on (from zero)
  void watch(std::thread::id id) {
    news = 0;
    deletes = 0;
    watched = id;
  }
  void stop() { watched = std::thread::id{}; }
};

inline AllocationCounter allocations;  // constant-initialised: usable before main

namespace detail {
inline bool counted_thread() {
  return allocations.watched.load(std::memory_order_relaxed) == std::this_thread::get_id();
}
inline void* counted_alloc(std::size_t size) {
  if (counted_thread()) allocations.news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
inline void* counted_alloc_nothrow(std::size_t size) noexcept {
  try {
    return counted_alloc(size);
  } catch (...) {
    return nullptr;
  }
}
inline void counted_free(void* p) noexcept {
  if (p && counted_thread()) allocations.deletes.fetch_add(1, std::memory_order_relaxed);
  std::free(p);
}
}  // namespace detail

}  // namespace kme::testing

void* operator new(std::size_t size) { return kme::testing::detail::counted_alloc(size); }
void* operator new[](std::size_t size) { return kme::testing::detail::counted_alloc(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return kme::testing::detail::counted_alloc_nothrow(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return kme::testing::detail::counted_alloc_nothrow(size);
}
void operator delete(void* p) noexcept { kme::testing::detail::counted_free(p); }
void operator delete[](void* p) noexcept { kme::testing::detail::counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { kme::testing::detail::counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { kme::testing::detail::counted_free(p); }
