#include "nets/tape.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include "nets/kernels/kernels.h"

namespace ssli::nets {

namespace {

// Process CPU time: the profile stays meaningful on a shared machine (with
// several threads it also counts their spin-waiting).
double Now() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// In the precision of the step's forward products (tape.h).
template <typename T>
void RunBackward(BackwardStep<T>* step) {
  const PrecisionScope precision(step->precision);
  step->Backward();
}

}  // namespace

BlockMask BlockMask::Only(std::initializer_list<int> blocks) {
  BlockMask mask(0);
  for (int b : blocks) mask.Add(b);
  return mask;
}

BlockMask& BlockMask::Add(int block) {
  CHECK(block >= 0 && block < kMaxBlocks) << "block id " << block;
  bits_ |= uint64_t{1} << block;
  return *this;
}

template <typename T>
Tape<T>::Tape() : values_(size_t{1} << 18), adjoints_(size_t{1} << 18) {
  steps_.reserve(1024);
}

template <typename T>
Tape<T>::BlockScope::BlockScope(Tape* tape, int block)
    : tape_(tape), previous_(tape->current_block_) {
  CHECK(block >= kNoBlock && block < kMaxBlocks) << "block id " << block;
  tape_->current_block_ = block;
  if (tape_->profiling_) {
    start_seconds_ = Now();
    start_flops_ = kernels::GemmFlops();
    start_bytes_ = tape_->values_.bytes_used();
  }
}

template <typename T>
Tape<T>::BlockScope::~BlockScope() {
  if (tape_->profiling_) {
    const int b = tape_->current_block_ + 1;
    tape_->profile_.forward_seconds[b] += Now() - start_seconds_;
    tape_->profile_.forward_flops[b] += kernels::GemmFlops() - start_flops_;
    tape_->profile_.value_bytes[b] += tape_->values_.bytes_used() - start_bytes_;
  }
  tape_->current_block_ = previous_;
}

template <typename T>
Tape<T>::~Tape() {
  for (ScratchSlot& slot : scratch_) std::free(slot.data);
}

template <typename T>
void* Tape<T>::ScratchBytes(int slot, size_t bytes) {
  CHECK(slot >= 0 && slot < kScratchSlots) << "scratch slot " << slot;
  ScratchSlot& s = scratch_[slot];
  if (bytes > s.bytes) {
    std::free(s.data);
    s.bytes = std::max(bytes, s.bytes + s.bytes / 2);
    s.bytes = (s.bytes + Arena::kAlignment - 1) & ~(Arena::kAlignment - 1);
    s.data = std::aligned_alloc(Arena::kAlignment, s.bytes);
    CHECK(s.data != nullptr) << "tape: out of memory for " << s.bytes << " scratch bytes";
  }
  return s.data;
}

template <typename T>
void Tape<T>::Reset() {
  peak_bytes_ = std::max(peak_bytes_, values_.bytes_used() + adjoints_.bytes_used());
  values_.Reset();
  adjoints_.Reset();
  steps_.clear();
  leaves_.clear();
  current_block_ = kNoBlock;
}

template <typename T>
Var<T> Tape<T>::NewResult(int rows, int cols, bool requires_grad) {
  CHECK(rows >= 0 && cols >= 0) << "negative shape " << rows << " x " << cols;
  auto* record = values_.New<TensorRecord<T>>();
  record->tape = this;
  record->size = static_cast<int64_t>(rows) * cols;
  record->value = values_.AllocateArray<T>(record->size);
  record->requires_grad = requires_grad && recording_;
  return Var<T>(record, rows, cols);
}

template <typename T>
Var<T> Tape<T>::Constant(int rows, int cols) {
  return NewResult(rows, cols, false);
}

template <typename T>
Var<T> Tape<T>::Zeros(int rows, int cols) {
  Var<T> v = Constant(rows, cols);
  std::memset(v.mutable_value(), 0, sizeof(T) * v.size());
  return v;
}

template <typename T>
Var<T> Tape<T>::Parameter(T* value, T* gradient, int rows, int cols) {
  auto* record = values_.New<TensorRecord<T>>();
  record->tape = this;
  record->size = static_cast<int64_t>(rows) * cols;
  record->value = value;
  record->adjoint = gradient;
  record->requires_grad = recording_ && gradient != nullptr;
  record->is_parameter = true;
  if (record->requires_grad) leaves_.push_back({gradient, record->size, num_steps()});
  return Var<T>(record, rows, cols);
}

template <typename T>
T* Tape<T>::AdjointForWrite(TensorRecord<T>* record, bool* accumulate) {
  if (!record->requires_grad) return nullptr;
  if (record->is_parameter || record->adjoint_sweep == sweep_) {
    *accumulate = true;
    return record->adjoint;
  }
  if (record->adjoint == nullptr) record->adjoint = adjoints_.AllocateArray<T>(record->size);
  record->adjoint_sweep = sweep_;
  *accumulate = false;
  return record->adjoint;
}

template <typename T>
T* Tape<T>::AdjointForAccumulate(TensorRecord<T>* record) {
  bool accumulate;
  T* adjoint = AdjointForWrite(record, &accumulate);
  if (adjoint != nullptr && !accumulate) std::memset(adjoint, 0, sizeof(T) * record->size);
  return adjoint;
}

template <typename T>
void Tape<T>::Backward(const Var<T>& loss, const BlockMask& mask, T seed) {
  CHECK_EQ(loss.size(), 1) << "Backward needs a scalar loss; use BackwardFrom";
  BackwardFrom(loss, &seed, mask);
}

template <typename T>
void Tape<T>::BackwardFrom(const Var<T>& output, const T* seed_adjoint, const BlockMask& mask) {
  CHECK(output.tape() == this) << "value of another tape";
  ++sweep_;
  bool accumulate = false;
  T* adjoint = AdjointForWrite(output.record(), &accumulate);
  if (adjoint == nullptr) return;  // nothing on the tape depends on a parameter
  for (int64_t i = 0; i < output.size(); ++i) {
    adjoint[i] = accumulate ? adjoint[i] + seed_adjoint[i] : seed_adjoint[i];
  }
  Sweep(mask, nullptr);
  peak_bytes_ = std::max(peak_bytes_, values_.bytes_used() + adjoints_.bytes_used());
}

template <typename T>
void Tape<T>::ObservedBackward(const Var<T>& loss, const BlockMask& mask,
                               const SweepObserver& observer) {
  CHECK_EQ(loss.size(), 1) << "Backward needs a scalar loss";
  CHECK(loss.tape() == this) << "value of another tape";
  observer(num_steps());
  ++sweep_;
  bool accumulate = false;
  T* adjoint = AdjointForWrite(loss.record(), &accumulate);
  if (adjoint != nullptr) {
    adjoint[0] = accumulate ? adjoint[0] + T(1) : T(1);
    Sweep(mask, &observer);
  }
  observer(0);
  peak_bytes_ = std::max(peak_bytes_, values_.bytes_used() + adjoints_.bytes_used());
}

template <typename T>
void Tape<T>::Sweep(const BlockMask& mask, const SweepObserver* observer) {
  for (int64_t i = num_steps() - 1; i >= 0; --i) {
    BackwardStep<T>* step = steps_[i];
    if (step->output->adjoint_sweep != sweep_ || !mask.Allows(step->block)) {
      continue;  // no gradient reached it, or it is masked out
    }
    if (!profiling_) {
      RunBackward(step);
      if (observer != nullptr) (*observer)(i);
      continue;
    }
    const double t0 = Now();
    const int64_t f0 = kernels::GemmFlops();
    const size_t a0 = adjoints_.bytes_used();
    RunBackward(step);
    profile_.backward_seconds[step->block + 1] += Now() - t0;
    profile_.backward_flops[step->block + 1] += kernels::GemmFlops() - f0;
    profile_.adjoint_bytes[step->block + 1] += adjoints_.bytes_used() - a0;
    if (observer != nullptr) (*observer)(i);
  }
}

template <typename T>
TapeMemory Tape<T>::memory() const {
  TapeMemory m;
  m.value_bytes = values_.bytes_used();
  m.adjoint_bytes = adjoints_.bytes_used();
  m.peak_bytes = std::max(peak_bytes_, m.value_bytes + m.adjoint_bytes);
  m.reserved_bytes = values_.bytes_reserved() + adjoints_.bytes_reserved();
  for (const ScratchSlot& slot : scratch_) m.reserved_bytes += slot.bytes;
  m.steps = static_cast<int64_t>(steps_.size());
  return m;
}

template class Tape<float>;
template class Tape<double>;

}  // namespace ssli::nets
