// A sparse matrix assembled from a fixed sequence of (row, column, value) emissions: the first
// pass (Record) fixes the pattern, every later pass (Values) must emit the same (row, column)
// sequence and sums each emission into its entry. Duplicates are summed, so the code that emits
// need not know which blocks overlap. For a symmetric matrix stored as its lower triangle
// (IPOPT's Hessian): Add puts an entry of the upper triangle on its mirror (for a block emitted
// once), AddSymmetric drops it (for a symmetric block emitted in full).
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace ocp {
namespace collocation {

class TripletAssembler {
 public:
  explicit TripletAssembler(bool lower_triangle) : lower_(lower_triangle) {}

  void BeginRecord();
  void EndRecord();  // fixes the pattern: sorted unique entries
  // values has nnz() entries; they are set to 0 first.
  void BeginValues(double* values);
  void EndValues();  // checks that the sequence was the recorded one (std::logic_error if not)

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

 private:
  void Emit(int row, int col, double value) {
    if (recording_) {
      emitted_.push_back({row, col});
    } else {
      if (next_ >= slot_.size()) Overrun();
      values_[slot_[next_++]] += value;
    }
  }
  [[noreturn]] static void Overrun();
  struct Entry {
    int row, col;
  };
  bool lower_;
  bool recording_ = false;
  std::vector<Entry> emitted_;
  std::vector<int> slot_;  // emission -> entry
  std::vector<int> rows_, cols_;
  double* values_ = nullptr;
  size_t next_ = 0;
};

}  // namespace collocation
}  // namespace ocp
