#pragma once
// voxbench::core::ShardedCounter: an event counter that many threads bump without a locked
// instruction (a locked add costs a collision check about a tenth of its time).
//
// Each thread takes a process-wide slot number on its first add; slot n of a counter is a cache
// line written by that thread only, with a plain load and store, so no count is lost. Threads past
// the first kSlots - 1 share the last slot through an atomic add. total() sums the slots (relaxed:
// exact once the adding threads are done, as with one relaxed atomic).
#include <array>
#include <atomic>
#include <cstdint>

namespace voxbench::core {

class ShardedCounter {
 public:
  static constexpr unsigned kSlots = 32;

  void add() noexcept {
    const unsigned s = slot();
    if (s < kSlots - 1) {
      std::atomic<std::uint64_t>& v = slots_[s].value;
      v.store(v.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    } else {
      slots_[kSlots - 1].value.fetch_add(1, std::memory_order_relaxed);
    }
  }

  /// Adds `n` at once (the same slot rules as add()).
  void add(std::uint64_t n) noexcept {
    const unsigned s = slot();
    if (s < kSlots - 1) {
      std::atomic<std::uint64_t>& v = slots_[s].value;
      v.store(v.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
    } else {
      slots_[kSlots - 1].value.fetch_add(n, std::memory_order_relaxed);
    }
  }

  [[nodiscard]] std::uint64_t total() const noexcept {
    std::uint64_t sum = 0;
    for (const Slot& s : slots_) sum += s.value.load(std::memory_order_relaxed);
    return sum;
  }

 private:
  struct alignas(64) Slot {
    std::atomic<std::uint64_t> value{0};
  };

  // This thread's slot number (the order in which threads first added to any counter).
  static unsigned slot() noexcept {
    static std::atomic<unsigned> next{0};
    thread_local const unsigned mine = next.fetch_add(1, std::memory_order_relaxed);
    return mine;
  }

  std::array<Slot, kSlots> slots_{};
};

}  // namespace voxbench::core
