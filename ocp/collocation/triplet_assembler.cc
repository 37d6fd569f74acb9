#include "ocp/collocation/triplet_assembler.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace ocp {
namespace collocation {

void TripletAssembler::BeginRecord() {
  recording_ = true;
  position_ = 0;
}

void TripletAssembler::Record(int row, int col, double value) {
  const bool nonzero = value != 0.0;  // NaN counts as non-zero
  if (passes_ == 0) {
    emitted_.push_back({row, col, nonzero});
  } else {
    if (position_ >= emitted_.size() || emitted_[position_].row != row ||
        emitted_[position_].col != col)
      throw std::logic_error("TripletAssembler: a pattern pass emitted another sequence");
    emitted_[position_].nonzero = emitted_[position_].nonzero || nonzero;
  }
  ++position_;
}

void TripletAssembler::EndRecord() {
  recording_ = false;
  if (passes_++ > 0 && position_ != emitted_.size())
    throw std::logic_error("TripletAssembler: a pattern pass emitted another sequence");
  std::vector<int> order(emitted_.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [this](int a, int b) {
    const Entry &x = emitted_[a], &y = emitted_[b];
    return x.col != y.col ? x.col < y.col : x.row < y.row;
  });
  slot_.assign(emitted_.size(), -1);
  rows_.clear();
  cols_.clear();
  dropped_ = 0;
  for (int k : order) {
    const Entry& e = emitted_[k];
    if (!e.nonzero) {
      ++dropped_;
      continue;
    }
    if (rows_.empty() || rows_.back() != e.row || cols_.back() != e.col) {
      rows_.push_back(e.row);
      cols_.push_back(e.col);
    }
    slot_[k] = static_cast<int>(rows_.size()) - 1;
  }
}

void TripletAssembler::BeginValues(double* values) {
  values_ = values;
  std::fill(values, values + rows_.size(), 0.0);
  next_ = 0;
  lost_ = false;
}

void TripletAssembler::Overrun() {
  throw std::logic_error("TripletAssembler: the value pass emitted more entries than recorded");
}

void TripletAssembler::EndValues() {
  if (next_ != slot_.size())
    throw std::logic_error("TripletAssembler: the value pass emitted another sequence");
  if (lost_)
    throw std::logic_error(
        "TripletAssembler: an emission that was zero at every pattern pass is non-zero (an "
        "element derivative that is not analytic)");
}

}  // namespace collocation
}  // namespace ocp
