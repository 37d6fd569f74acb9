// TripletAssembler (ocp/collocation/triplet_assembler.h): duplicates summed, the lower triangle
// of a symmetric matrix, emissions zero at every pattern pass dropped from the pattern, and a
// value pass that puts a non-zero on a dropped emission refused.
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "ocp/collocation/triplet_assembler.h"

namespace ocp {
namespace collocation {
namespace {

// Emits (0,0) a, (1,0) b, (0,1) c, (0,0) d.
void Emit(TripletAssembler* t, double a, double b, double c, double d) {
  t->Add(0, 0, a);
  t->Add(1, 0, b);
  t->Add(0, 1, c);
  t->Add(0, 0, d);
}

TEST(TripletAssembler, DropsTheEmissionsZeroAtEveryPatternPass) {
  TripletAssembler t(false);
  t.BeginRecord();
  Emit(&t, 1.0, 0.0, 0.0, 0.0);
  t.EndRecord();
  t.BeginRecord();
  Emit(&t, 0.0, 2.0, 0.0, 0.0);
  t.EndRecord();
  // (0,1) was zero at both passes; (0,0) non-zero at one of its two emissions.
  EXPECT_EQ(t.rows(), (std::vector<int>{0, 1}));
  EXPECT_EQ(t.cols(), (std::vector<int>{0, 0}));
  EXPECT_EQ(t.emissions(), 4u);
  EXPECT_EQ(t.dropped(), 2u);
  std::vector<double> v(t.nnz());
  t.BeginValues(v.data());
  Emit(&t, 1.5, 3.0, 0.0, 0.0);
  t.EndValues();
  EXPECT_EQ(v, (std::vector<double>{1.5, 3.0}));
  t.BeginValues(v.data());
  Emit(&t, 1.0, 1.0, 0.5, 0.0);
  EXPECT_THROW(t.EndValues(), std::logic_error);
}

TEST(TripletAssembler, SumsDuplicatesIntoTheLowerTriangle) {
  TripletAssembler t(true);
  t.BeginRecord();
  Emit(&t, 1.0, 1.0, 1.0, 1.0);
  t.EndRecord();
  EXPECT_EQ(t.rows(), (std::vector<int>{0, 1}));
  EXPECT_EQ(t.cols(), (std::vector<int>{0, 0}));
  std::vector<double> v(t.nnz());
  t.BeginValues(v.data());
  Emit(&t, 1.0, 2.0, 3.0, 4.0);  // (0,1) is mirrored onto (1,0)
  t.EndValues();
  EXPECT_EQ(v, (std::vector<double>{5.0, 5.0}));
}

TEST(TripletAssembler, RefusesAnotherSequence) {
  TripletAssembler t(false);
  t.BeginRecord();
  Emit(&t, 1.0, 1.0, 1.0, 1.0);
  t.EndRecord();
  t.BeginRecord();
  t.Add(0, 0, 1.0);
  EXPECT_THROW(t.Add(0, 1, 1.0), std::logic_error);  // the recorded second is (1,0)
}

}  // namespace
}  // namespace collocation
}  // namespace ocp
