// The checker's sweep over node and aisle occupancy (Shamos & Hoey 1976,
// "Geometric intersection problems", FOCS: in a sweep over time, two
// intervals overlap exactly when one begins while the other is open).
//
// A stay at a node lasts from the AGV's place or arrival there to its next
// departure; a drive over a one-lane aisle from departure to arrival. Two
// stays of different AGVs clash when one begins while the other is open, and
// on an aisle only when they drive it in opposite directions. Ends that touch
// are fine: whether the other left at the same instant is only known once the
// instant's last event is read, so arrivals are judged at the end of their
// instant (end_instant). Two stays that begin at one instant clash when both
// outlast it; they are reported once the first of them ends (it is named
// first), or at the end of the trace, the lower AGV first.
#pragma once

#include "trace_check_findings.hpp"

#include "agvsim/core/trace.hpp"
#include "agvsim/graph/layout.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace agvsim::trace_check {

class OccupancySweep {
 public:
  explicit OccupancySweep(const Layout& layout);

  // The events must come in time order; other kinds do not concern it.
  void on_place(const TraceEvent& e, std::uint64_t seq, Findings& out);
  void on_depart(const TraceEvent& e, std::uint64_t seq, Findings& out);
  void on_arrive(const TraceEvent& e, std::uint64_t seq, Findings& out);
  // Every event of the current instant has been read.
  void end_instant(Findings& out);
  // The trace is over (after end_instant): what stays open lasts for ever.
  void end_trace(Findings& out);

  // 0 when the departure drives its aisle from `from` to `to`, 1 the other way.
  int direction(const TraceEvent& depart) const;

 private:
  enum class Place : std::uint8_t { none, node, aisle };

  struct Track {
    NodeIndex node = kNoNode;  // where it stands, or stood last
    NodeIndex driving_to = kNoNode;
    int direction = 0;  // of the current drive
    // The list it is on: standing on a node or driving a one-lane aisle.
    Place on = Place::none;
    std::uint32_t on_index = 0;
    double since_s = 0.0;
    std::uint64_t since_seq = 0;  // the event that began the stay
    std::size_t next = kNoAgv;    // the next AGV on the same list
  };
  // A stay begun in the current instant, judged at its end.
  struct Arrival {
    Place place = Place::none;
    std::uint32_t index = 0;
    std::size_t agv = 0;
    std::uint64_t seq = 0;
    int direction = 0;
    double time_s = 0.0;
  };
  // Two clashing stays begun at one instant, waiting for the first to end.
  struct Tie {
    Place place = Place::none;
    std::uint32_t index = 0;
    std::size_t agv_x = 0, agv_y = 0;
    std::uint64_t seq_x = 0, seq_y = 0;
    double time_s = 0.0;
  };

  Track& track(std::size_t agv);
  std::size_t& head(Place place, std::uint32_t index);
  void join(std::size_t agv, Place place, std::uint32_t index, const TraceEvent& e, std::uint64_t seq);
  void leave(std::size_t agv, Findings& out);
  void report(Place place, std::uint32_t index, std::size_t first, std::size_t second, double time_s,
              Findings& out) const;

  const Layout& layout_;
  std::vector<char> one_lane_;          // by aisle
  std::vector<std::size_t> at_node_;    // by node: the first AGV standing there
  std::vector<std::size_t> on_aisle_;   // by aisle: the first AGV driving it (one-lane aisles only)
  std::vector<Track> tracks_;           // by AGV
  std::vector<Arrival> arrivals_;
  std::vector<Tie> ties_;
};

}  // namespace agvsim::trace_check
