#include "nets/arena.h"

#include <algorithm>
#include <cstdlib>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <glog/logging.h>

namespace ssli::nets {
namespace {

size_t RoundUp(size_t bytes) { return (bytes + Arena::kAlignment - 1) & ~(Arena::kAlignment - 1); }

}  // namespace

Arena::Arena(size_t initial_block_bytes)
    : initial_block_bytes_(RoundUp(std::max<size_t>(initial_block_bytes, kAlignment))) {}

Arena::~Arena() {
  for (Block& block : blocks_) std::free(block.data);
}

void Arena::AddBlock(size_t min_bytes) {
  size_t size = initial_block_bytes_;
  if (!blocks_.empty()) size = std::max(size, 2 * blocks_.back().size);
  size = std::max(size, RoundUp(min_bytes));
  // Large blocks are 2 MiB aligned and marked for transparent huge pages: a
  // first touch then faults once per 2 MiB instead of once per 4 KiB, which
  // is expensive on virtual machines.
  constexpr size_t kHugePage = size_t{2} << 20;
  const bool huge = size >= kHugePage;
  if (huge) size = (size + kHugePage - 1) & ~(kHugePage - 1);
  void* data = std::aligned_alloc(huge ? kHugePage : kAlignment, size);
  CHECK(data != nullptr) << "arena: out of memory allocating " << size << " bytes";
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (huge) madvise(data, size, MADV_HUGEPAGE);
#endif
  blocks_.push_back({static_cast<char*>(data), size});
}

void* Arena::Allocate(size_t bytes) {
  bytes = RoundUp(std::max<size_t>(bytes, 1));
  if (blocks_.empty()) AddBlock(bytes);
  while (offset_ + bytes > blocks_[current_].size) {
    used_before_current_ += blocks_[current_].size;
    offset_ = 0;
    ++current_;
    if (current_ == blocks_.size()) AddBlock(bytes);
  }
  void* p = blocks_[current_].data + offset_;
  offset_ += bytes;
  peak_ = std::max(peak_, bytes_used());
  return p;
}

void Arena::Reset() {
  // The blocks are kept as they are: replacing them by one block of their
  // total size would hand the next step fresh pages, i.e. a page fault and
  // a page clear per 4 KiB (2 MiB with huge pages) of the whole step again
  // every time a step grows (an eval chunk with more lane nodes than any
  // before). Kept, only the new block's memory is first-touched.
  current_ = 0;
  offset_ = 0;
  used_before_current_ = 0;
}

size_t Arena::bytes_reserved() const {
  size_t total = 0;
  for (const Block& block : blocks_) total += block.size;
  return total;
}

}  // namespace ssli::nets
