// The shipped warehouse of the paper (data/paper): what Section 5.1 and
// Table 1 say about it, and that the committed files are what the generator writes.
#include "../data/paper/paper_tasks.hpp"
#include "../data/paper/paper_warehouse.hpp"

#include "agvsim/graph/connectivity.hpp"
#include "agvsim/graph/geometry.hpp"
#include "agvsim/io/layout_io.hpp"
#include "agvsim/io/task_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace agvsim {
namespace {

const std::string kPaperDir = AGVSIM_SOURCE_DIR "/data/paper";

class PaperLayout : public ::testing::Test {
 protected:
  const Layout& layout() const { return layout_; }

 private:
  Layout layout_ = load_layout_folder(kPaperDir);
};

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  std::string bytes(in ? static_cast<std::size_t>(in.tellg()) : 0, '\0');
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return bytes;
}

std::set<NodeIndex> neighbours(const Layout& layout, NodeIndex n) {
  std::set<NodeIndex> out;
  for (const auto& arc : layout.arcs_from(n)) out.insert(arc.to);
  for (const auto& arc : layout.arcs_into(n)) out.insert(arc.to);
  return out;
}

TEST_F(PaperLayout, HasTheOutlineOfSection51) {
  ASSERT_TRUE(layout().has_explicit_outline());
  EXPECT_DOUBLE_EQ(layout().outline().width_m, 82.0);
  EXPECT_DOUBLE_EQ(layout().outline().height_m, 66.0);
}

TEST_F(PaperLayout, HasThirtyNineRacksInThirteenRowsOfThree) {
  std::set<std::string> rack_ids;
  for (const auto& o : layout().obstacles()) {
    if (o.kind == "rack") rack_ids.insert(o.id);
  }
  EXPECT_EQ(rack_ids.size(), 39u);
  for (int row = 1; row <= 13; ++row) {
    for (int rack = 1; rack <= 3; ++rack) {
      EXPECT_TRUE(rack_ids.contains(fmt::format("R{:02}-{}", row, rack))) << row << "-" << rack;
    }
  }
}

TEST_F(PaperLayout, HasAnOfficeRoomWithNoNodeInside) {
  int offices = 0;
  for (const auto& o : layout().obstacles()) {
    if (o.kind != "office") continue;
    ++offices;
    for (const auto& node : layout().nodes()) EXPECT_FALSE(strictly_inside(node.position, o)) << node.id;
  }
  EXPECT_EQ(offices, 1);
}

TEST_F(PaperLayout, ResolvesEverySlotOfTheTwentySixFacesToOneNodeBesideItsRack) {
  for (int face = 0; face < 26; ++face) {
    const int row = face / 2;  // 0-based row; even faces are west faces
    for (int slot = 1; slot <= 24; ++slot) {
      const auto code = paper::slot_code(face, slot);
      const auto found = layout().resolve(code);
      ASSERT_EQ(found.size(), 1u) << code;
      const auto& node = layout().node(found.front());
      EXPECT_TRUE(node.kind == NodeKind::rack || node.kind == NodeKind::halt) << code;
      // The rack holding this slot: row `row`, rack (slot - 1) / 8.
      const auto& rack = layout().obstacles().at(static_cast<std::size_t>(row * 3 + (slot - 1) / 8));
      ASSERT_EQ(rack.id, fmt::format("R{:02}-{}", row + 1, (slot - 1) / 8 + 1));
      const double face_x = face % 2 == 0 ? rack.x_m : rack.x_m + rack.width_m;
      // On the aisle beside the face; a halt bay against the wall lies across it.
      EXPECT_LE(std::abs(node.position.x_m - face_x), 3.0 + 1e-9) << code;
      EXPECT_GE(node.position.y_m, rack.y_m) << code;
      EXPECT_LE(node.position.y_m, rack.y_m + rack.height_m) << code;
    }
  }
}

TEST_F(PaperLayout, NamesA02AndB12AsHaltBays) {
  for (const char* code : {"A02", "B12"}) {
    const auto n = layout().find(code);
    ASSERT_TRUE(n.has_value()) << code;
    EXPECT_EQ(layout().node(*n).kind, NodeKind::halt) << code;
  }
}

TEST_F(PaperLayout, PutsEveryHaltBayOnASpurSoTheAisleStaysFree) {
  const auto halts = layout().nodes_of_kind(NodeKind::halt);
  EXPECT_GE(halts.size(), 14u * 3u);  // one per rack segment per narrow aisle
  for (const auto h : halts) {
    const auto next = neighbours(layout(), h);
    ASSERT_EQ(next.size(), 1u) << layout().node(h).id;
    EXPECT_NE(layout().node(*next.begin()).kind, NodeKind::halt);
  }
}

TEST_F(PaperLayout, LoadsAllThirtyTasksOfTable1WithReachableEndpoints) {
  const auto tasks = load_tasks(kPaperDir + "/tasks.csv", layout());
  ASSERT_EQ(tasks.size(), 30u);
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const auto& task = tasks[i];
    EXPECT_EQ(task.id, fmt::format("{:02}", i + 1));
    EXPECT_EQ(task.load_name, paper::kTable1Tasks[i].load);
    EXPECT_EQ(task.unload_name, paper::kTable1Tasks[i].unload);
    EXPECT_EQ(to_string(task.type), paper::kTable1Tasks[i].type);
    ASSERT_TRUE(task.agv.has_value());
    EXPECT_EQ(*task.agv, i);  // task i belongs to AGV i (0-based in memory)
    EXPECT_DOUBLE_EQ(task.release_s, 0.0);
    EXPECT_FALSE(task.load_nodes.empty());
    EXPECT_FALSE(task.unload_nodes.empty());
  }
  EXPECT_EQ(tasks[15].load_name, "I09");  // the paper prints "109"
}

TEST_F(PaperLayout, NeverUsesAHaltBayAsATable1Endpoint) {
  for (const auto& task : paper::kTable1Tasks) {
    for (const auto name : {task.load, task.unload}) {
      for (const auto n : layout().resolve(name)) {
        EXPECT_NE(layout().node(n).kind, NodeKind::halt) << name;
      }
    }
  }
}

TEST_F(PaperLayout, HasAtLeastThirtyParkSpotsOnSpurs) {
  const auto parks = layout().resolve("Park");
  EXPECT_GE(parks.size(), 30u);
  EXPECT_EQ(parks.size(), layout().nodes_of_kind(NodeKind::park).size());
  for (const auto p : parks) {
    EXPECT_EQ(layout().node(p).kind, NodeKind::park);
    EXPECT_EQ(neighbours(layout(), p).size(), 1u) << layout().node(p).id;
  }
}

TEST_F(PaperLayout, HasDoorBaysChargersAndRepairNodesUnderTheirAliases) {
  const auto doors = layout().resolve("Door");
  EXPECT_GE(doors.size(), 2u);
  for (const auto d : doors) EXPECT_EQ(layout().node(d).kind, NodeKind::door);
  for (const auto c : layout().resolve("Charger")) EXPECT_EQ(layout().node(c).kind, NodeKind::charger);
  EXPECT_GE(layout().resolve("Charger").size(), 1u);
  const auto repairs = layout().resolve("Repair");
  EXPECT_EQ(repairs.size(), 2u);
  for (const auto r : repairs) EXPECT_EQ(layout().node(r).kind, NodeKind::repair);
}

TEST_F(PaperLayout, KeepsNarrowAislesToOneLaneAndMainAislesWide) {
  std::size_t wide = 0;
  for (const auto& aisle : layout().aisles()) {
    const auto from = layout().node(aisle.from).kind;
    const auto to = layout().node(aisle.to).kind;
    if (from == NodeKind::rack || to == NodeKind::rack || from == NodeKind::halt ||
        to == NodeKind::halt) {
      EXPECT_EQ(aisle.lanes, 1) << layout().node(aisle.from).id << "-" << layout().node(aisle.to).id;
    }
    if (aisle.lanes >= 2) ++wide;
  }
  EXPECT_GT(wide, 0u);
  const auto cross = layout().find("cross1-00");
  ASSERT_TRUE(cross.has_value());
  const auto east = layout().find("cross1-02");
  ASSERT_TRUE(east.has_value());
  const auto arc = layout().arc_between(*cross, *east);
  ASSERT_TRUE(arc.has_value());
  EXPECT_GE(layout().aisle(arc->aisle).lanes, 2);
}

TEST_F(PaperLayout, ReachesEveryNodeFromTheParks) {
  const auto parks = layout().nodes_of_kind(NodeKind::park);
  const auto reached = reachable_from(layout(), parks);
  for (NodeIndex n = 0; n < layout().node_count(); ++n) {
    EXPECT_TRUE(reached[n]) << layout().node(n).id;
  }
  EXPECT_EQ(strong_component_count(layout()), 1u);
}

TEST(PaperLayoutGenerator, RegeneratesTheCommittedFilesByteForByte) {
  const auto folder = std::filesystem::temp_directory_path() /
                      ("agvsim-paper-regenerate-" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  write_layout_folder(paper::build_paper_warehouse(), folder.string());
  std::ofstream(folder / "tasks.csv", std::ios::binary) << paper::table1_tasks_csv();
  for (const char* file : {"nodes.csv", "edges.csv", "obstacles.csv", "layout.csv", "tasks.csv"}) {
    const auto committed = read_bytes(std::filesystem::path(kPaperDir) / file);
    ASSERT_FALSE(committed.empty()) << file;
    EXPECT_EQ(read_bytes(folder / file), committed)
        << file << " differs from the generator's output: rebuild and run generate_paper_layout";
  }
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace agvsim
