// Shared by the LIF tests: the examples of the LIF specification (read from
// ../shared/standards/lif/LIF.md, never copied into the project), and
// comparing two layouts as graphs.
#pragma once

#include "agvsim/graph/layout.hpp"
#include "io_test_files.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace agvsim::test {

inline std::string lif_spec_folder() { return std::string(AGVSIM_SOURCE_DIR) + "/../shared/standards/lif"; }

// The JSON of example `section` ("10.13") of LIF.md; nullopt when the file is absent.
inline std::optional<std::string> lif_example(const std::string& section) {
  std::ifstream in(lif_spec_folder() + "/LIF.md");
  if (!in) return std::nullopt;
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const auto heading = text.find("\n## " + section + " ");
  if (heading == std::string::npos) return std::nullopt;
  const auto fence = text.find("```json", heading);
  if (fence == std::string::npos) return std::nullopt;
  const auto start = text.find('\n', fence) + 1;
  const auto end = text.find("```", start);
  return text.substr(start, end - start);
}

inline bool mentions(const std::string& text, const std::string& phrase) {
  return text.find(phrase) != std::string::npos;
}

// The aisle joining the two named nodes (either way round, unless
// `from_a_only`: then only an aisle written from a to b), if any.
inline std::optional<Aisle> aisle_between(const Layout& layout, const std::string& a, const std::string& b,
                                          bool from_a_only = false) {
  const auto from = layout.find(a), to = layout.find(b);
  if (!from || !to) return std::nullopt;
  for (const auto& aisle : layout.aisles()) {
    if (aisle.from == *from && aisle.to == *to) return aisle;
    if (!from_a_only && aisle.from == *to && aisle.to == *from) return aisle;
  }
  return std::nullopt;
}

// Same node ids (in order), kinds, positions and aliases; same aisles (in
// order), lengths, directions, speed limits and lanes.
inline void expect_same_graph(const Layout& expected, const Layout& actual) {
  ASSERT_EQ(actual.node_count(), expected.node_count());
  for (NodeIndex n = 0; n < expected.node_count(); ++n) {
    const auto& e = expected.node(n);
    const auto& a = actual.node(n);
    EXPECT_EQ(a.id, e.id);
    EXPECT_EQ(a.kind, e.kind) << e.id;
    EXPECT_EQ(a.position, e.position) << e.id;
    EXPECT_EQ(a.aliases, e.aliases) << e.id;
  }
  ASSERT_EQ(actual.aisle_count(), expected.aisle_count());
  for (AisleIndex i = 0; i < expected.aisle_count(); ++i) {
    const auto& e = expected.aisle(i);
    const auto& a = actual.aisle(i);
    const std::string name = expected.node(e.from).id + "-" + expected.node(e.to).id;
    EXPECT_EQ(a.from, e.from) << name;
    EXPECT_EQ(a.to, e.to) << name;
    EXPECT_NEAR(a.length_m, e.length_m, 1e-9) << name;
    EXPECT_EQ(a.direction, e.direction) << name;
    EXPECT_EQ(a.max_speed_mps, e.max_speed_mps) << name;
    EXPECT_EQ(a.lanes, e.lanes) << name;
  }
}

}  // namespace agvsim::test
