// Table 1 of the paper (Section 5.2): thirty transfer tasks, task i fixed to
// AGV i. The table prints task 16's rack as "109"; it is I09 (face I, slot 09),
// the only reading that fits the pattern of its neighbours I08 and I16.
#pragma once

#include <fmt/format.h>

#include <array>
#include <string>
#include <string_view>

namespace agvsim::paper {

struct PaperTask {
  std::string_view type;
  std::string_view load;
  std::string_view unload;
};

inline constexpr std::array<PaperTask, 30> kTable1Tasks = {{
    {"delivered", "Door", "A24"},   {"delivered", "Door", "A17"},
    {"delivered", "Door", "A16"},   {"delivered", "Door", "A09"},
    {"delivered", "Door", "A08"},   {"delivered", "Door", "A01"},
    {"delivered", "Door", "E24"},   {"delivered", "Door", "E17"},
    {"delivered", "Door", "E16"},   {"delivered", "Door", "E09"},
    {"delivered", "Door", "E08"},   {"delivered", "Door", "E01"},
    {"transported", "I24", "Door"}, {"transported", "I17", "Door"},
    {"transported", "I16", "Door"}, {"transported", "I09", "Door"},
    {"transported", "I08", "Door"}, {"transported", "I01", "Door"},
    {"transported", "M24", "Door"}, {"transported", "M17", "Door"},
    {"transported", "M16", "Door"}, {"transported", "M09", "Door"},
    {"transported", "M08", "Door"}, {"transported", "M01", "Door"},
    {"relocated", "Q24", "Z01"},    {"relocated", "Q17", "Z08"},
    {"relocated", "Q16", "Z09"},    {"relocated", "S24", "W01"},
    {"relocated", "S17", "W08"},    {"relocated", "S16", "W09"},
}};

// tasks.csv text: ids 01..30, every task released at time 0, AGV column 1-based.
inline std::string table1_tasks_csv() {
  std::string out = "id,type,load,unload,release_s,agv\n";
  for (std::size_t i = 0; i < kTable1Tasks.size(); ++i) {
    const auto& t = kTable1Tasks[i];
    out += fmt::format("{:02},{},{},{},0,{}\n", i + 1, t.type, t.load, t.unload, i + 1);
  }
  return out;
}

}  // namespace agvsim::paper
