// The layout's arc table: the order of each node's out- and in-arcs (the
// order Boost's adjacency_list gave, on which every search's tie-breaking
// rests), arc_between, the tabulated headings, and that layout.hpp brings in
// no Boost header.
#include "agvsim/graph/layout.hpp"

// Any Boost header includes boost/config.hpp. This file includes nothing but
// layout.hpp and GoogleTest (the tests' precompiled header holds no more), so
// the guard is set only if layout.hpp pulled Boost in again.
#ifdef BOOST_CONFIG_HPP
#error "agvsim/graph/layout.hpp includes Boost: keep Boost.Graph inside graph/'s sources"
#endif

#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <vector>

namespace agvsim {
namespace {

struct Expected {
  NodeIndex to;
  AisleIndex aisle;
};

std::vector<Expected> as_expected(std::span<const Arc> arcs) {
  std::vector<Expected> out;
  for (const Arc& arc : arcs) out.push_back({arc.to, arc.aisle});
  return out;
}

bool operator==(const Expected& a, const Expected& b) { return a.to == b.to && a.aisle == b.aisle; }

// A(0,0) B(3,0) C(3,4) D(0,4); aisles in this order:
//   0 A-B two-way, 1 C->B one-way (6 m), 2 A-C two-way, 3 D->A one-way,
//   4 B-C two-way (5 m): C -> B is offered by aisles 1 and 4.
class LayoutArcsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    layout.add_node(Node{"A", NodeKind::waypoint, Point{0.0, 0.0}, {}});
    layout.add_node(Node{"B", NodeKind::waypoint, Point{3.0, 0.0}, {}});
    layout.add_node(Node{"C", NodeKind::waypoint, Point{3.0, 4.0}, {}});
    layout.add_node(Node{"D", NodeKind::waypoint, Point{0.0, 4.0}, {}});
    add(A, B, 3.0, AisleDirection::both);
    add(C, B, 6.0, AisleDirection::forward);
    add(A, C, 5.0, AisleDirection::both);
    add(D, A, 4.0, AisleDirection::forward);
    add(B, C, 5.0, AisleDirection::both);
  }
  void add(NodeIndex from, NodeIndex to, double length_m, AisleDirection direction) {
    layout.add_aisle(Aisle{from, to, length_m, direction, kNoSpeedLimit, 1});
  }

  static constexpr NodeIndex A = 0, B = 1, C = 2, D = 3;
  Layout layout;
};

TEST_F(LayoutArcsTest, OutArcsComeInTheOrderTheirAislesWereAdded) {
  EXPECT_EQ(as_expected(layout.arcs_from(A)), (std::vector<Expected>{{B, 0}, {C, 2}}));
  EXPECT_EQ(as_expected(layout.arcs_from(B)), (std::vector<Expected>{{A, 0}, {C, 4}}));
  EXPECT_EQ(as_expected(layout.arcs_from(C)), (std::vector<Expected>{{B, 1}, {A, 2}, {B, 4}}));
  EXPECT_EQ(as_expected(layout.arcs_from(D)), (std::vector<Expected>{{A, 3}}));
  EXPECT_EQ(layout.arc_count(), 8u);  // three two-way aisles twice, two one-way once
}

TEST_F(LayoutArcsTest, InArcsNameTheirTailAndComeInTheOrderTheirAislesWereAdded) {
  EXPECT_EQ(as_expected(layout.arcs_into(A)), (std::vector<Expected>{{B, 0}, {C, 2}, {D, 3}}));
  EXPECT_EQ(as_expected(layout.arcs_into(B)), (std::vector<Expected>{{A, 0}, {C, 1}, {C, 4}}));
  EXPECT_EQ(as_expected(layout.arcs_into(C)), (std::vector<Expected>{{A, 2}, {B, 4}}));
  EXPECT_TRUE(layout.arcs_into(D).empty());  // D is left by a one-way aisle only
}

TEST_F(LayoutArcsTest, ArcsCarryTheirAisleLengthAndSpeedLimit) {
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    for (const Arc& arc : layout.arcs_from(n)) {
      EXPECT_EQ(arc.length_m, layout.aisle(arc.aisle).length_m);
      EXPECT_EQ(arc.max_speed_mps, layout.aisle(arc.aisle).max_speed_mps);
    }
  }
}

TEST_F(LayoutArcsTest, ArcBetweenTakesTheShortestAisleAndRespectsOneWays) {
  const auto c_to_b = layout.arc_between(C, B);
  ASSERT_TRUE(c_to_b.has_value());
  EXPECT_EQ(c_to_b->aisle, 4u);  // 5 m beats the one-way 6 m aisle added first
  EXPECT_EQ(c_to_b->length_m, 5.0);
  ASSERT_TRUE(layout.arc_between(D, A).has_value());
  EXPECT_FALSE(layout.arc_between(A, D).has_value());  // against the one-way aisle
  EXPECT_FALSE(layout.arc_between(B, D).has_value());  // no aisle at all
  EXPECT_FALSE(layout.arc_between(A, A).has_value());
}

TEST_F(LayoutArcsTest, HeadingsAreTheDirectionEachArcIsDriven) {
  const auto position = [&](NodeIndex n) { return layout.node(n).position; };
  for (NodeIndex n = 0; n < layout.node_count(); ++n) {
    for (const Arc& arc : layout.arcs_from(n)) {
      EXPECT_EQ(arc.heading_rad, std::atan2(position(arc.to).y_m - position(n).y_m,
                                            position(arc.to).x_m - position(n).x_m));
    }
    for (const Arc& arc : layout.arcs_into(n)) {  // driven from arc.to into n
      EXPECT_EQ(arc.heading_rad, std::atan2(position(n).y_m - position(arc.to).y_m,
                                            position(n).x_m - position(arc.to).x_m));
    }
  }
  EXPECT_DOUBLE_EQ(layout.arc_between(A, B)->heading_rad, 0.0);
  EXPECT_DOUBLE_EQ(layout.arc_between(B, A)->heading_rad, std::atan2(0.0, -3.0));  // pi
}

TEST_F(LayoutArcsTest, ArcsFollowAislesAddedAfterAFirstRead) {
  ASSERT_EQ(layout.arcs_from(D).size(), 1u);
  add(D, C, 3.0, AisleDirection::both);
  EXPECT_EQ(as_expected(layout.arcs_from(D)), (std::vector<Expected>{{A, 3}, {C, 5}}));
  EXPECT_EQ(as_expected(layout.arcs_into(D)), (std::vector<Expected>{{C, 5}}));
  EXPECT_EQ(layout.arc_count(), 10u);
}

TEST_F(LayoutArcsTest, ACopyHasTheSameArcsAndKeepsThemWhenTheOriginalChanges) {
  ASSERT_EQ(layout.arcs_from(C).size(), 3u);  // built before the copy
  const Layout copy = layout;
  add(D, C, 3.0, AisleDirection::both);
  EXPECT_EQ(as_expected(copy.arcs_from(C)), (std::vector<Expected>{{B, 1}, {A, 2}, {B, 4}}));
  EXPECT_EQ(as_expected(copy.arcs_into(D)), std::vector<Expected>{});
  EXPECT_EQ(as_expected(layout.arcs_into(D)), (std::vector<Expected>{{C, 5}}));
}

}  // namespace
}  // namespace agvsim
