#pragma once
// The hand-off between a producer that runs at its own pace (perception, at camera rate) and a
// consumer on a control loop (the filter, at up to 1 kHz): the consumer always gets the newest
// complete value, never waits, never allocates, and cannot be held up by the producer.
//
// Three slots: one the producer writes, one the consumer reads, and one in the middle, the
// newest published. publish() swaps the producer's slot with the middle one; latest() swaps the
// consumer's slot with the middle one when the middle holds something newer. Each is one atomic
// exchange: wait-free and bounded, with no lock either side can hold. A value is never read
// while it is written (the slots the two sides hold are always different), and values that the
// consumer did not get to in time are overwritten, not queued.
//
// The slots are three copies of one initial value, made at construction, so a value's storage
// (a capacity of boxes, say) is allocated before the loop starts; after that, filling a slot by
// assignment into that storage allocates nothing (tests/constraints/kinematics_alloc_test.cpp, TripleBuffer.*).
//
// One producer thread and one consumer thread. The producer must fill every part of writeSlot()
// it uses before publish(): the slot it gets back holds an older value, not the last one.

#include <array>
#include <atomic>
#include <cstdint>
#include <utility>

namespace tangent {

template <class T>
class TripleBuffer {
 public:
  // every slot a copy of `initial` (latest() returns it until the first publish)
  explicit TripleBuffer(const T& initial) : slots_{initial, initial, initial} {}

  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  // producer: the slot to fill; it stays the producer's until publish()
  T& writeSlot() { return slots_[write_]; }
  // producer: make writeSlot() the newest value, and take a free slot to write next
  void publish() {
    // release: the slot's contents are visible to the consumer that acquires this index
    write_ = middle_.exchange(static_cast<std::uint8_t>(write_ | kFresh), std::memory_order_acq_rel) & kIndex;
  }

  // consumer: the newest published value (or the initial one); the reference stays valid and
  // unchanged until the consumer's next call to latest()
  const T& latest() {
    if (middle_.load(std::memory_order_relaxed) & kFresh)
      read_ = middle_.exchange(read_, std::memory_order_acq_rel) & kIndex;
    return slots_[read_];
  }
  // consumer: whether a value newer than the last latest() is waiting
  bool fresh() const { return (middle_.load(std::memory_order_relaxed) & kFresh) != 0; }

 private:
  static constexpr std::uint8_t kIndex = 0x3, kFresh = 0x4;
  std::array<T, 3> slots_;
  // slot indices: the producer's and the consumer's are each touched by one thread only
  std::uint8_t write_ = 0;
  std::uint8_t read_ = 1;
  // index of the middle slot | kFresh when not yet read; on its own cache line, so the two
  // sides' writes to their own indices and slots do not bounce it
  alignas(64) std::atomic<std::uint8_t> middle_{2};
  static_assert(std::atomic<std::uint8_t>::is_always_lock_free, "the hand-off must not lock");
};

}  // namespace tangent
