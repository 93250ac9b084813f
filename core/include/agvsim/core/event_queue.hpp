// The future-event list of the discrete-event engine.
//
// Events are ordered by (time, priority, insertion sequence): two events at the
// same time always run in the same order, whatever the heap does internally,
// so a run is reproducible. Time is a double in seconds because motion is
// continuous (a 90 degree turn at 1 rad/s lasts pi/2 s) and integer ticks would
// round every duration; all arithmetic happens in one thread in a fixed order,
// so the doubles themselves are reproducible too.
#pragma once

#include <cassert>
#include <cstdint>
#include <algorithm>
#include <vector>

namespace agvsim {

using EventId = std::uint64_t;

template <typename Payload>
class EventQueue {
 public:
  struct Entry {
    double time_s;
    int priority;  // lower runs first among equal times
    EventId id;    // insertion sequence, the final tie-break
    Payload payload;
  };

  EventId schedule(double time_s, int priority, Payload payload) {
    assert(time_s >= now_s_ && "events cannot be scheduled in the past");
    const EventId id = next_id_++;
    heap_.push_back(Entry{time_s, priority, id, std::move(payload)});
    std::push_heap(heap_.begin(), heap_.end(), Later{});
    cancelled_.push_back(false);
    ++live_;
    return id;
  }

  // Cancelling an event that already ran or was cancelled is a no-op.
  void cancel(EventId id) {
    if (id < cancelled_.size() && !cancelled_[id]) {
      cancelled_[id] = true;
      --live_;
    }
  }

  bool empty() const { return live_ == 0; }
  std::size_t size() const { return live_; }  // live (not cancelled) events
  double now_s() const { return now_s_; }
  // Moves the clock forward to time_s with nothing happening (the end of a
  // shift); events still pending are later and stay pending.
  void advance_to(double time_s) {
    assert(time_s >= now_s_ && (empty() || peek().time_s >= time_s));
    now_s_ = time_s;
  }
  std::uint64_t processed() const { return processed_; }

  // Removes and returns the next live event and advances the clock to it.
  Entry pop() {
    assert(!empty());
    for (;;) {
      std::pop_heap(heap_.begin(), heap_.end(), Later{});
      Entry e = std::move(heap_.back());
      heap_.pop_back();
      if (cancelled_[e.id]) continue;
      cancelled_[e.id] = true;  // marks it as run, so a late cancel is a no-op
      --live_;
      ++processed_;
      now_s_ = e.time_s;
      return e;
    }
  }

  const Entry& peek() {
    drop_cancelled_top();
    return heap_.front();
  }

 private:
  struct Later {
    bool operator()(const Entry& a, const Entry& b) const {
      if (a.time_s != b.time_s) return a.time_s > b.time_s;
      if (a.priority != b.priority) return a.priority > b.priority;
      return a.id > b.id;
    }
  };
  void drop_cancelled_top() {
    while (!heap_.empty() && cancelled_[heap_.front().id]) {
      std::pop_heap(heap_.begin(), heap_.end(), Later{});
      heap_.pop_back();
    }
  }

  std::vector<Entry> heap_;
  std::vector<bool> cancelled_;  // indexed by EventId: cancelled or already run
  EventId next_id_ = 0;
  std::size_t live_ = 0;
  std::uint64_t processed_ = 0;
  double now_s_ = 0.0;
};

}  // namespace agvsim
