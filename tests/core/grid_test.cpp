#include <gtest/gtest.h>

#include "evg/core/error.hpp"
#include "evg/core/grid.hpp"

namespace evg {

TEST(GridSpec, LinearIndexRoundTrips) {
  GridSpec s;
  s.dims = CellIndex(7, 5, 3);
  for (std::size_t n = 0; n < s.cell_count(); ++n) EXPECT_EQ(s.linear(s.cell_of_linear(n)), n);
}

TEST(GridSpec, CellOfCentreIsTheCell) {
  GridSpec s;
  s.origin = Vec3(-1, -2, -0.5);
  s.dims = CellIndex(10, 10, 10);
  s.cell_size = 0.1;
  const CellIndex c(3, 7, 9);
  EXPECT_EQ(s.cell_of(s.centre(c)), c);
  EXPECT_FALSE(s.contains(s.cell_of(Vec3(-1.01, 0, 0))));
  EXPECT_TRUE(s.contains(s.cell_of(s.origin)));
  EXPECT_FALSE(s.contains(s.cell_of(s.max_corner())));
}

TEST(GridSpec, ValidateRejectsBadValues) {
  GridSpec s;
  s.cell_size = 0;
  EXPECT_THROW(s.validate(), InputError);
  s.cell_size = 0.02;
  s.dims = CellIndex(0, 1, 1);
  EXPECT_THROW(s.validate(), InputError);
}

TEST(Thresholds, TwoThresholdsClassify) {
  const Thresholds t;
  EXPECT_EQ(t.classify(0.6f), CellClass::kOccupied);
  EXPECT_EQ(t.classify(0.0f), CellClass::kUnknown);
  EXPECT_EQ(t.classify(0.5f), CellClass::kUnknown);
  EXPECT_EQ(t.classify(-0.51f), CellClass::kEmpty);
}

TEST(DenseGrid, CloneIsDeep) {
  GridSpec s;
  s.dims = CellIndex(2, 2, 2);
  DenseGrid<float> a(s, 1.0f);
  DenseGrid<float> b = a.clone();
  b[0] = 5;
  EXPECT_EQ(a[0], 1.0f);
  EXPECT_EQ(b.size(), 8u);
}

}  // namespace evg
