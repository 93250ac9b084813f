#include "agvsim/core/event_queue.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace agvsim {
namespace {

TEST(EventQueue, RunsByTimeThenPriorityThenInsertion) {
  EventQueue<int> q;
  q.schedule(2.0, 0, 1);
  q.schedule(1.0, 5, 2);
  q.schedule(1.0, 1, 3);
  q.schedule(1.0, 1, 4);
  q.schedule(0.5, 9, 5);
  std::vector<int> order;
  while (!q.empty()) order.push_back(q.pop().payload);
  EXPECT_EQ(order, (std::vector<int>{5, 3, 4, 2, 1}));
  EXPECT_DOUBLE_EQ(q.now_s(), 2.0);
  EXPECT_EQ(q.processed(), 5u);
}

TEST(EventQueue, CancelledEventsNeverRun) {
  EventQueue<int> q;
  const EventId a = q.schedule(1.0, 0, 1);
  q.schedule(2.0, 0, 2);
  q.cancel(a);
  EXPECT_EQ(q.size(), 1u);
  EXPECT_EQ(q.pop().payload, 2);
  EXPECT_TRUE(q.empty());
}

TEST(EventQueue, CancellingAnEventThatRanIsANoOp) {
  EventQueue<int> q;
  const EventId a = q.schedule(1.0, 0, 1);
  q.schedule(2.0, 0, 2);
  EXPECT_EQ(q.pop().payload, 1);
  q.cancel(a);
  EXPECT_EQ(q.size(), 1u);
  q.cancel(a);
  EXPECT_EQ(q.pop().payload, 2);
}

TEST(EventQueue, PeekSkipsCancelledEvents) {
  EventQueue<int> q;
  const EventId a = q.schedule(1.0, 0, 1);
  q.schedule(3.0, 0, 2);
  q.cancel(a);
  EXPECT_DOUBLE_EQ(q.peek().time_s, 3.0);
}

}  // namespace
}  // namespace agvsim
