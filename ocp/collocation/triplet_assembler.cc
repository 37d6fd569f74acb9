#include "ocp/collocation/triplet_assembler.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace ocp {
namespace collocation {

void TripletAssembler::BeginRecord() {
  recording_ = true;
  emitted_.clear();
}

void TripletAssembler::EndRecord() {
  recording_ = false;
  std::vector<int> order(emitted_.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [this](int a, int b) {
    const Entry &x = emitted_[a], &y = emitted_[b];
    return x.col != y.col ? x.col < y.col : x.row < y.row;
  });
  slot_.assign(emitted_.size(), -1);
  rows_.clear();
  cols_.clear();
  for (int k : order) {
    const Entry& e = emitted_[k];
    if (rows_.empty() || rows_.back() != e.row || cols_.back() != e.col) {
      rows_.push_back(e.row);
      cols_.push_back(e.col);
    }
    slot_[k] = static_cast<int>(rows_.size()) - 1;
  }
  emitted_.clear();
  emitted_.shrink_to_fit();
}

void TripletAssembler::BeginValues(double* values) {
  values_ = values;
  std::fill(values, values + rows_.size(), 0.0);
  next_ = 0;
}

void TripletAssembler::Overrun() {
  throw std::logic_error("TripletAssembler: the value pass emitted more entries than recorded");
}

void TripletAssembler::EndValues() {
  if (next_ != slot_.size())
    throw std::logic_error("TripletAssembler: the value pass emitted another sequence");
}

}  // namespace collocation
}  // namespace ocp
