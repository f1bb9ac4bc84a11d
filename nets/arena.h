// A bump allocator freed in bulk: the memory of one training step.
//
// Allocate() hands out 64-byte aligned pieces of large blocks (each new
// block at least twice the last); Reset() makes all of them invalid at once
// and keeps every block, so a training loop that repeats the same step
// allocates nothing after its first step, and a step that outgrows the
// blocks first-touches only the block it adds. A piece that does not fit
// in the rest of a block starts the next one (the rest is left unused).
// Objects placed with New() are never destroyed: they must be trivially
// destructible.
//
//   Arena arena;
//   float* buffer = arena.AllocateArray<float>(1024);
//   Node* node = arena.New<Node>(args...);
//   arena.Reset();  // buffer and node are gone; the memory stays reserved
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace ssli::nets {

class Arena {
 public:
  static constexpr size_t kAlignment = 64;

  explicit Arena(size_t initial_block_bytes = size_t{1} << 20);
  ~Arena();
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;

  // `bytes` of uninitialised memory, kAlignment-aligned; valid until Reset().
  void* Allocate(size_t bytes);

  template <typename U>
  U* AllocateArray(int64_t count) {
    return static_cast<U*>(Allocate(sizeof(U) * static_cast<size_t>(count)));
  }

  template <typename U, typename... Args>
  U* New(Args&&... args) {
    static_assert(std::is_trivially_destructible_v<U>, "arena objects are never destroyed");
    return new (Allocate(sizeof(U))) U(std::forward<Args>(args)...);
  }

  // Frees every allocation in bulk (see the header comment).
  void Reset();

  size_t bytes_used() const { return used_before_current_ + offset_; }
  size_t bytes_reserved() const;
  // The largest bytes_used() since construction.
  size_t peak_bytes_used() const { return peak_; }

 private:
  struct Block {
    char* data;
    size_t size;
  };
  void AddBlock(size_t min_bytes);

  size_t initial_block_bytes_;
  std::vector<Block> blocks_;
  size_t current_ = 0;              // index of the block being filled
  size_t offset_ = 0;               // bytes used in blocks_[current_]
  size_t used_before_current_ = 0;  // bytes used (incl. padding) in earlier blocks
  size_t peak_ = 0;
};

}  // namespace ssli::nets
