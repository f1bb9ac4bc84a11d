// Reverse-mode automatic differentiation on a tape of matrix-valued nodes.
//
// A Var is a row-major matrix on a Tape. Ops (ops_*.h) compute their result
// right away and, when a gradient is wanted, record one BackwardStep whose
// Backward() is a few kernel calls (GEMMs, norms, gathers), never one node
// per scalar. Backward() sweeps the steps in reverse recording order (no
// sort), so a step runs after every consumer of its output. Values, adjoints
// and steps live in arenas reset in bulk by Reset(): a training loop that
// records the same graph every step allocates nothing after the first one.
//
// Adjoints are created on first write in a sweep (the first contribution is
// assigned, later ones are added), so nothing is zeroed and a step whose
// output no gradient reached is skipped. Parameters are leaves that alias
// the model's flat parameter and gradient vectors (parameters.h): their
// adjoint *is* the gradient accumulator, which sweeps always add to.
//
// Stop-gradient by block (SPEC §6): every step is tagged with the block that
// was current when it was recorded (BlockScope). A sweep given a BlockMask
// runs only the steps of the allowed blocks (untagged steps always run), so
// its adjoints reach only parameters of those blocks; values produced by
// other blocks act as constants. One forward pass thus serves several
// losses: one sweep per loss, each with its own mask.
//
//   Tape<float> tape;
//   Var<float> x = tape.Constant(rows, cols, data);
//   Var<float> loss = Sum(Relu(Linear(x, w, b)));
//   tape.Backward(loss);                  // gradients land in w's and b's store
//   tape.Backward(pretext, BlockMask::Only({a2a, pretext_rg}));
//   tape.Reset();                         // next step reuses the memory
//
// When is a parameter's gradient final in a sweep? A step can only read
// values that existed when it was recorded, so every step that writes a
// parameter leaf's adjoint was recorded after the leaf: once a sweep has run
// the steps recorded after a parameter's first leaf, that parameter's
// gradient is final (parameter_leaves(), SweepObserver). This is what lets
// the gradient sum across ranks start during the sweep (docs/cluster.md).
//
// Precision by op (nets/precision.h): every step is also tagged with the
// precision of the products its forward ran in (PrecisionInUse() when it
// was recorded, e.g. float32 inside a PrecisionScope under bf16), and a
// sweep runs its Backward() in that precision, on the sweeping thread; the
// products of one op thus share one precision in both passes.
//
// T is float for training and double for gradient checks. A Tape is not
// thread-safe; kernels parallelise inside each op.
#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <utility>
#include <vector>

#include <glog/logging.h>

#include "nets/arena.h"
#include "nets/precision.h"

namespace ssli::nets {

inline constexpr int kNoBlock = -1;
inline constexpr int kMaxBlocks = 64;

// The parameter blocks a backward sweep may reach (see the header comment).
class BlockMask {
 public:
  static BlockMask All() { return BlockMask(~uint64_t{0}); }
  static BlockMask Only(std::initializer_list<int> blocks);
  BlockMask& Add(int block);
  bool Allows(int block) const { return block < 0 || ((bits_ >> block) & 1) != 0; }

 private:
  explicit BlockMask(uint64_t bits) : bits_(bits) {}
  uint64_t bits_ = 0;
};

template <typename T>
class Tape;

// Called by a sweep with `first_done`: steps [first_done, steps recorded)
// have run (or been skipped); first with the step count (none run yet),
// last with 0 (the sweep is over).
using SweepObserver = std::function<void(int64_t first_done)>;

// A parameter leaf of the tape (Tape::Parameter): its gradient accumulator
// gradient[0, size) and the number of steps recorded before it.
template <typename T>
struct ParameterLeaf {
  const T* gradient = nullptr;
  int64_t size = 0;
  int64_t steps_before = 0;
};

// The storage of one tape value. Arena-allocated and owned by the tape.
template <typename T>
struct TensorRecord {
  Tape<T>* tape = nullptr;
  T* value = nullptr;
  T* adjoint = nullptr;  // parameters: the gradient accumulator
  int64_t size = 0;
  uint32_t adjoint_sweep = 0;  // sweep that last initialised `adjoint`
  bool requires_grad = false;
  bool is_parameter = false;
};

// A rows x cols row-major matrix on a tape: a cheap handle (copy freely).
template <typename T>
class Var {
 public:
  Var() = default;
  Var(TensorRecord<T>* record, int rows, int cols) : record_(record), rows_(rows), cols_(cols) {}

  bool valid() const { return record_ != nullptr; }
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int64_t size() const { return static_cast<int64_t>(rows_) * cols_; }
  const T* value() const { return record_->value; }
  T value(int r, int c) const { return record_->value[static_cast<int64_t>(r) * cols_ + c]; }
  // Writable values, only to fill a freshly created constant before use.
  T* mutable_value() const { return record_->value; }
  // The adjoint left by the last sweep, or null if that sweep did not reach it.
  const T* adjoint() const;
  bool requires_grad() const { return record_->requires_grad; }
  Tape<T>* tape() const { return record_->tape; }
  TensorRecord<T>* record() const { return record_; }
  // The same storage seen as rows x cols; rows * cols must equal size().
  Var Reshape(int rows, int cols) const;

 private:
  TensorRecord<T>* record_ = nullptr;
  int rows_ = 0;
  int cols_ = 0;
};

// One recorded op: propagates `output`'s adjoint to the op's inputs. Steps
// live in the tape's arena and are never destroyed, so they hold only
// pointers, sizes and small PODs (checked at Record()).
template <typename T>
class BackwardStep {
 public:
  virtual void Backward() = 0;

  TensorRecord<T>* output = nullptr;
  int block = kNoBlock;
  Precision precision = Precision::kFloat32;  // of its forward's products

 protected:
  ~BackwardStep() = default;
};

// Process CPU time and GEMM work per block, collected when profiling is on
// (the forward part inside BlockScopes, the backward part per step of a sweep).
struct TapeProfile {
  double forward_seconds[kMaxBlocks + 1] = {};  // index block + 1 (0: no block)
  double backward_seconds[kMaxBlocks + 1] = {};
  int64_t forward_flops[kMaxBlocks + 1] = {};
  int64_t backward_flops[kMaxBlocks + 1] = {};
  int64_t value_bytes[kMaxBlocks + 1] = {};    // values, statistics and indices recorded
  int64_t adjoint_bytes[kMaxBlocks + 1] = {};  // adjoints created by the block's steps
};

struct TapeMemory {
  size_t value_bytes = 0;     // values, indices and op scratch of this step
  size_t adjoint_bytes = 0;   // adjoints of this step
  size_t peak_bytes = 0;      // peak of value + adjoint bytes since construction
  size_t reserved_bytes = 0;  // arena and scratch memory held
  int64_t steps = 0;          // recorded backward steps
};

template <typename T>
class Tape {
 public:
  Tape();
  ~Tape();
  Tape(const Tape&) = delete;
  Tape& operator=(const Tape&) = delete;

  // Forgets every value, adjoint and step; keeps the memory.
  void Reset();

  // Where parameter leaves made by Parameters<T>::OnTape put their adjoints:
  // null = the Parameters' own gradient vector, else a flat vector of the same
  // layout (one per tape when several tapes run in parallel, see sharded_step.h).
  void set_parameter_gradients(T* flat) { parameter_gradients_ = flat; }
  T* parameter_gradients() const { return parameter_gradients_; }

  // Off (inference): nothing is recorded and no value requires a gradient.
  void set_recording(bool recording) { recording_ = recording; }
  bool recording() const { return recording_; }

  // An uninitialised constant to fill through mutable_value().
  Var<T> Constant(int rows, int cols);
  // A constant copied (and converted) from `values` (rows * cols, row-major).
  template <typename U>
  Var<T> Constant(int rows, int cols, const U* values);
  Var<T> Zeros(int rows, int cols);
  // A leaf aliasing parameter storage: `value` and `gradient` hold rows * cols
  // values and outlive the tape's use of them.
  Var<T> Parameter(T* value, T* gradient, int rows, int cols);

  // For ops: a new result; it requires a gradient iff `requires_grad` and recording.
  Var<T> NewResult(int rows, int cols, bool requires_grad);
  // For ops: uninitialised memory valid until Reset().
  template <typename U>
  U* NewArray(int64_t count) {
    return values_.AllocateArray<U>(count);
  }
  // For ops: memory for temporaries of one op call, valid until the next
  // Scratch() call with the same slot (0 <= slot < kScratchSlots). Reused
  // across ops and steps, so it never adds to the arenas.
  static constexpr int kScratchSlots = 4;
  template <typename U>
  U* Scratch(int slot, int64_t count) {
    return static_cast<U*>(ScratchBytes(slot, sizeof(U) * static_cast<size_t>(count)));
  }
  // For ops: records `Step(args...)` as the producer of `output` (which must
  // require a gradient), tagged with the current block and precision.
  template <typename Step, typename... Args>
  Step* Record(const Var<T>& output, Args&&... args);

  // Sweeps back from the scalar `loss` (seed d loss = `seed`), running only
  // steps of blocks in `mask`. Parameter gradients accumulate.
  void Backward(const Var<T>& loss, const BlockMask& mask = BlockMask::All(), T seed = T(1));
  // The same from any value with the given seed adjoint (output.size() values).
  void BackwardFrom(const Var<T>& output, const T* seed_adjoint,
                    const BlockMask& mask = BlockMask::All());
  // Backward() that reports its progress to `observer` after every step (see
  // SweepObserver). The observer runs on the sweeping thread.
  void ObservedBackward(const Var<T>& loss, const BlockMask& mask, const SweepObserver& observer);

  // The parameter leaves recorded since Reset(), in recording order.
  const std::vector<ParameterLeaf<T>>& parameter_leaves() const { return leaves_; }
  int64_t num_steps() const { return static_cast<int64_t>(steps_.size()); }

  // For steps: where to write `record`'s adjoint contribution, or null if it
  // needs none. *accumulate is false for the first write of a sweep (assign).
  T* AdjointForWrite(TensorRecord<T>* record, bool* accumulate);
  // For steps that write only part of an adjoint: the buffer, zeroed on its
  // first write of the sweep, to be added to; null if no gradient is needed.
  T* AdjointForAccumulate(TensorRecord<T>* record);
  uint32_t sweep() const { return sweep_; }

  // The block new steps are tagged with; set through BlockScope.
  int current_block() const { return current_block_; }
  class BlockScope {
   public:
    BlockScope(Tape* tape, int block);
    ~BlockScope();
    BlockScope(const BlockScope&) = delete;
    BlockScope& operator=(const BlockScope&) = delete;

   private:
    Tape* tape_;
    int previous_;
    double start_seconds_ = 0;
    int64_t start_flops_ = 0;
    size_t start_bytes_ = 0;
  };

  // Off by default; accumulates into profile() until cleared.
  void set_profiling(bool profiling) { profiling_ = profiling; }
  const TapeProfile& profile() const { return profile_; }
  void ClearProfile() { profile_ = TapeProfile(); }

  TapeMemory memory() const;

 private:
  void Sweep(const BlockMask& mask, const SweepObserver* observer);
  void* ScratchBytes(int slot, size_t bytes);

  struct ScratchSlot {
    void* data = nullptr;
    size_t bytes = 0;
  };

  Arena values_;
  Arena adjoints_;
  std::vector<BackwardStep<T>*> steps_;
  std::vector<ParameterLeaf<T>> leaves_;
  bool recording_ = true;
  int current_block_ = kNoBlock;
  uint32_t sweep_ = 0;
  size_t peak_bytes_ = 0;
  bool profiling_ = false;
  TapeProfile profile_;
  T* parameter_gradients_ = nullptr;
  ScratchSlot scratch_[kScratchSlots];
};

// ---- implementation of the templates above ----

template <typename T>
const T* Var<T>::adjoint() const {
  if (record_->is_parameter) return record_->adjoint;
  return record_->adjoint_sweep == record_->tape->sweep() && record_->adjoint_sweep != 0
             ? record_->adjoint
             : nullptr;
}

template <typename T>
Var<T> Var<T>::Reshape(int rows, int cols) const {
  CHECK_EQ(static_cast<int64_t>(rows) * cols, size()) << "Reshape changes the size";
  return Var(record_, rows, cols);
}

template <typename T>
template <typename U>
Var<T> Tape<T>::Constant(int rows, int cols, const U* values) {
  Var<T> v = Constant(rows, cols);
  T* out = v.mutable_value();
  for (int64_t i = 0; i < v.size(); ++i) out[i] = static_cast<T>(values[i]);
  return v;
}

template <typename T>
template <typename Step, typename... Args>
Step* Tape<T>::Record(const Var<T>& output, Args&&... args) {
  static_assert(std::is_base_of_v<BackwardStep<T>, Step>);
  DCHECK(output.requires_grad());
  Step* step = values_.New<Step>(std::forward<Args>(args)...);
  step->output = output.record();
  step->block = current_block_;
  step->precision = PrecisionInUse();
  steps_.push_back(step);
  return step;
}

extern template class Tape<float>;
extern template class Tape<double>;

}  // namespace ssli::nets
