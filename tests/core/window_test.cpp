#include <gtest/gtest.h>

#include "bfar/core/window.hpp"

namespace bfar {
namespace {

TEST(Window, InteriorWindowSkipsGuardsAndCut) {
  const WindowRanges w = window_ranges(10, 100, 3, 2);
  EXPECT_EQ(w.left_begin, 5u);
  EXPECT_EQ(w.left_end, 8u);  // cells 5, 6, 7; guards 8, 9
  EXPECT_EQ(w.right_begin, 13u);
  EXPECT_EQ(w.right_end, 16u);  // guards 11, 12; cells 13, 14, 15
  EXPECT_EQ(w.cells(), (WindowCells{3, 3}));
}

TEST(Window, TruncatesAtBothEndsWithoutWrapping) {
  EXPECT_EQ(window_ranges(0, 100, 3, 2).cells(), (WindowCells{0, 3}));
  EXPECT_EQ(window_ranges(3, 100, 3, 2).cells(), (WindowCells{1, 3}));
  EXPECT_EQ(window_ranges(97, 100, 3, 2).cells(), (WindowCells{3, 0}));
  EXPECT_EQ(window_ranges(95, 100, 3, 2).cells(), (WindowCells{3, 2}));
  // Bins shorter than the window.
  EXPECT_EQ(window_ranges(1, 3, 20, 0).cells(), (WindowCells{1, 1}));
  EXPECT_EQ(window_ranges(0, 1, 20, 2).cells(), (WindowCells{0, 0}));
}

TEST(Window, GuardZeroTouchesTheCut) {
  const WindowRanges w = window_ranges(5, 10, 2, 0);
  EXPECT_EQ(w.left_begin, 3u);
  EXPECT_EQ(w.left_end, 5u);
  EXPECT_EQ(w.right_begin, 6u);
  EXPECT_EQ(w.right_end, 8u);
}

TEST(Window, EffectiveRankKeepsTheQuantile) {
  EXPECT_EQ(effective_rank(30, 40, 40), 30);
  EXPECT_EQ(effective_rank(30, 40, 20), 15);
  EXPECT_EQ(effective_rank(30, 40, 21), 16);  // 15.75 -> 16
  EXPECT_EQ(effective_rank(1, 40, 20), 1);    // never below 1
  EXPECT_EQ(effective_rank(40, 40, 3), 3);    // never above n_eff
  EXPECT_EQ(effective_rank(2, 4, 3), 2);      // 1.5 rounds up
}

TEST(Window, EffectiveTrimFloorsAndLeavesCells) {
  EXPECT_EQ(effective_trim(4, 40, 40), 4);
  EXPECT_EQ(effective_trim(4, 40, 25), 2);
  for (int n_eff = 1; n_eff <= 40; ++n_eff)
    EXPECT_LT(effective_trim(20, 40, n_eff) + effective_trim(19, 40, n_eff), n_eff);
}

}  // namespace
}  // namespace bfar
