// A sparse matrix assembled from a fixed sequence of (row, column, value) emissions. Pattern
// passes (BeginRecord .. EndRecord, one or more, each emitting the same sequence at another
// point) fix the pattern: the sorted unique entries of the emissions that were non-zero (or
// not a number) in at least one of them. Every later value pass (BeginValues .. EndValues) must
// emit the same sequence and sums each emission into its entry. Duplicates are summed, so the
// code that emits need not know which blocks overlap. For a symmetric matrix stored as its
// lower triangle (IPOPT's Hessian): Add puts an entry of the upper triangle on its mirror (for
// a block emitted once), AddSymmetric drops it (for a symmetric block emitted in full).
//
// Dropping the emissions that were zero at every pattern pass is what keeps the structural
// zeros of the elements' full local blocks (a revolute joint's Hessian is non-zero only in its
// two angles) out of the KKT matrix. It is exact when the pattern passes are at generic points
// and every emitted value is an analytic function of them (all of dae/'s elements): an entry
// that is zero at a random point is then zero everywhere. A value pass in which a dropped
// emission is non-zero throws std::logic_error rather than lose it.
#pragma once

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace ocp {
namespace collocation {

class TripletAssembler {
 public:
  explicit TripletAssembler(bool lower_triangle) : lower_(lower_triangle) {}

  void BeginRecord();
  void EndRecord();  // after the last pattern pass: fixes the pattern
  // values has nnz() entries; they are set to 0 first.
  void BeginValues(double* values);
  void EndValues();  // checks the sequence and the dropped emissions (std::logic_error)

  void Add(int row, int col, double value) {
    if (lower_ && row < col) std::swap(row, col);
    Emit(row, col, value);
  }
  void AddSymmetric(int row, int col, double value) {
    if (lower_ && row < col) return;
    Emit(row, col, value);
  }

  int nnz() const { return static_cast<int>(rows_.size()); }
  const std::vector<int>& rows() const { return rows_; }
  const std::vector<int>& cols() const { return cols_; }
  // Emissions of one pass and how many of them the pattern dropped.
  size_t emissions() const { return slot_.size(); }
  size_t dropped() const { return dropped_; }

 private:
  void Emit(int row, int col, double value) {
    if (recording_) {
      Record(row, col, value);
    } else {
      if (next_ >= slot_.size()) Overrun();
      const int slot = slot_[next_++];
      if (slot >= 0) {
        values_[slot] += value;
      } else if (value != 0.0) {
        lost_ = true;
      }
    }
  }
  void Record(int row, int col, double value);
  [[noreturn]] static void Overrun();
  struct Entry {
    int row, col;
    bool nonzero;
  };
  bool lower_;
  bool recording_ = false;
  bool lost_ = false;
  int passes_ = 0;       // pattern passes so far
  size_t position_ = 0;  // emission index within the current pattern pass
  std::vector<Entry> emitted_;
  std::vector<int> slot_;  // emission -> entry, -1: dropped
  std::vector<int> rows_, cols_;
  double* values_ = nullptr;
  size_t next_ = 0;
  size_t dropped_ = 0;
};

}  // namespace collocation
}  // namespace ocp
