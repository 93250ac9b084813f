// The scenarios agvsim ships (data/paper and every data/scenarios/* with
// tasks), for tests that hold a property over all of them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace agvsim::testing {

inline std::vector<std::filesystem::path> shipped_scenarios() {
  const std::filesystem::path root = std::filesystem::path(AGVSIM_SOURCE_DIR) / "data";
  std::vector<std::filesystem::path> folders{root / "paper"};
  for (const auto& entry : std::filesystem::directory_iterator(root / "scenarios")) {
    if (std::filesystem::exists(entry.path() / "tasks.csv")) folders.push_back(entry.path());
  }
  std::sort(folders.begin(), folders.end());
  return folders;
}

// The fleet size a scenario's settings.csv gives (0: one AGV per task). Its
// battery settings are left out: charging only adds energy.
inline std::size_t fleet_setting(const std::filesystem::path& folder) {
  std::ifstream settings(folder / "settings.csv");
  std::string line;
  while (std::getline(settings, line)) {
    if (line.rfind("agvs,", 0) == 0) return std::stoul(line.substr(5));
  }
  return 0;
}

}  // namespace agvsim::testing
