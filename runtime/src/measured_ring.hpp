// The measured angles of the last cycles, for readers that must not miss one (a recording's
// stamped pose events): the loop writes one slot per cycle with neither a lock nor an allocation,
// readers copy the cycles newer than the last they saw. Each slot has a sequence lock: a reader
// that raced the loop's overwrite of a slot drops that cycle and counts it lost.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "kme/runtime/control_loop.hpp"

namespace kme::server::detail {

class MeasuredRing {
 public:
  static constexpr std::size_t kSlots = 512;  // 5.12 s at 100 Hz

  // before the loop starts: the joints per sample, every slot empty
  void size(std::size_t joints) {
    n_ = joints;
    slots_ = std::make_unique<Slot[]>(kSlots);
    values_ = std::make_unique<std::atomic<double>[]>(kSlots * n_);
    newest_.store(0, std::memory_order_relaxed);
  }

  // the loop, once per cycle (cycle > 0, increasing)
  void write(std::uint64_t cycle, double time, const std::vector<double>& position) noexcept {
    if (!slots_) return;
    Slot& s = slots_[cycle % kSlots];
    s.seq.store((cycle << 1) | 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    s.time.store(time, std::memory_order_relaxed);
    std::atomic<double>* v = &values_[(cycle % kSlots) * n_];
    for (std::size_t j = 0; j < n_ && j < position.size(); ++j) v[j].store(position[j], std::memory_order_relaxed);
    s.seq.store(cycle << 1, std::memory_order_release);
    newest_.store(cycle, std::memory_order_release);
  }

  std::uint64_t newest() const noexcept { return newest_.load(std::memory_order_acquire); }

  // appends the cycles after `after` still held, oldest first; the newest cycle looked at (`after`
  // when none is new). *lost counts the cycles that were overwritten before they were read
  std::uint64_t read(std::uint64_t after, std::vector<MeasuredSample>& out, std::uint64_t* lost) const {
    const std::uint64_t newest = this->newest();
    if (!slots_ || newest <= after) return after;
    std::uint64_t first = after + 1;
    if (newest - after > kSlots - 1) {  // the oldest of them are gone (one slot may be being rewritten)
      if (lost) *lost += newest - (kSlots - 1) - after;
      first = newest - (kSlots - 1) + 1;
    }
    for (std::uint64_t c = first; c <= newest; ++c) {
      const Slot& s = slots_[c % kSlots];
      const std::uint64_t before = s.seq.load(std::memory_order_acquire);
      if (before != (c << 1)) {
        if (lost) ++*lost;
        continue;
      }
      MeasuredSample sample;
      sample.cycle = c;
      sample.time = s.time.load(std::memory_order_relaxed);
      sample.position.resize(n_);
      const std::atomic<double>* v = &values_[(c % kSlots) * n_];
      for (std::size_t j = 0; j < n_; ++j) sample.position[j] = v[j].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (s.seq.load(std::memory_order_relaxed) != before) {
        if (lost) ++*lost;
        continue;
      }
      out.push_back(std::move(sample));
    }
    return newest;
  }

 private:
  struct Slot {
    std::atomic<std::uint64_t> seq{0};
    std::atomic<double> time{0};
  };
  std::size_t n_ = 0;
  std::unique_ptr<Slot[]> slots_;
  std::unique_ptr<std::atomic<double>[]> values_;  // kSlots x n_
  std::atomic<std::uint64_t> newest_{0};
};

}  // namespace kme::server::detail
