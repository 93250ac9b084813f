// Model payloads of the Q-learners (docs/learning.md, "Model files"): the
// paper-action tables and the route-level residual tables. The container
// and its header are io/model_file.hpp's.
//
// Version 2 (written): a text line, then one binary section
// (model_payload_blocks.hpp) with per table its state keys, sorted and
// unique (u64, 1 x entries), and their values (f64, actions x entries; the
// route-level tables also their visit counts, u32, actions x entries).
// Version 1 (read): the same tables as text, an entry per line, 17
// significant digits (exact for a double).
#include "agvsim/policies/q_learning_policy.hpp"
#include "agvsim/policies/route_q_learning_policy.hpp"

#include "model_payload_blocks.hpp"
#include "model_payload_limits.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace agvsim {
namespace {
constexpr const char* kQTableMagic = "agvsim-qtables";
constexpr const char* kRouteQTableMagic = "agvsim-route-qlearning";
constexpr int kTextVersion = 1;
constexpr int kBinaryVersion = 2;

template <class Table>
std::vector<std::uint64_t> sorted_keys(const Table& table) {
  std::vector<std::uint64_t> keys;
  keys.reserve(table.size());
  for (const auto& [key, value] : table) keys.push_back(key);
  std::sort(keys.begin(), keys.end());
  return keys;
}

void check_version(int version, const char* what) {
  if (version < kTextVersion || version > kBinaryVersion) {
    throw std::runtime_error(std::string(what) + " format version " + std::to_string(version) +
                             (version > kBinaryVersion ? " is newer than" : " is not one") + " this agvsim reads (" +
                             std::to_string(kTextVersion) + " to " + std::to_string(kBinaryVersion) + ")");
  }
}

// The binary section starts after the text line's end.
void expect_line_end(std::istream& in, const char* what) {
  if (in.get() != '\n') throw std::runtime_error(std::string(what) + ": no line end before the binary section");
}

void check_block_count(const model_payload::BlockReader& section, std::uint64_t expected, std::size_t tables,
                       std::size_t per_table) {
  if (section.declared_blocks() != expected) {
    model_payload::BlockReader::fail(section.offset() - 8,
                                     "the section declares " + std::to_string(section.declared_blocks()) +
                                         " blocks, " + std::to_string(tables) + " tables of " +
                                         std::to_string(per_table) + " blocks have " + std::to_string(expected));
  }
}

// The keys of table `t`, read at payload offset `start`: sorted and unique,
// as save() writes them, so no entry is silently dropped on load.
std::vector<std::uint64_t> read_keys(model_payload::BlockReader& section, std::size_t t) {
  const std::uint64_t start = section.offset();
  std::vector<std::uint64_t> keys = section.columns<std::uint64_t>(1, "table " + std::to_string(t) + " keys");
  for (std::size_t i = 1; i < keys.size(); ++i) {
    if (keys[i] <= keys[i - 1]) {
      model_payload::BlockReader::fail(start, "table " + std::to_string(t) + " keys: entry " + std::to_string(i) +
                                                  " (key " + std::to_string(keys[i]) +
                                                  ") does not follow the one before: keys must be sorted and unique");
    }
  }
  return keys;
}

}  // namespace

void QLearningPolicy::save(std::ostream& out) const {
  out << kQTableMagic << ' ' << kBinaryVersion << ' ' << tables_.size() << ' ' << training_episodes_ << '\n';
  model_payload::BlockWriter section(out, 2 * static_cast<std::uint64_t>(tables_.size()));
  for (const QTable& table : tables_) {
    const std::vector<std::uint64_t> keys = sorted_keys(table);
    std::vector<double> values;
    values.reserve(keys.size() * kActionCount);
    for (const std::uint64_t key : keys) {
      const ActionValues& q = table.at(key);
      values.insert(values.end(), q.begin(), q.end());
    }
    section.write(keys.data(), 1, keys.size());
    section.write(values.data(), kActionCount, keys.size());
  }
  section.finish();
}

void QLearningPolicy::load(std::istream& in) {
  std::string magic;
  int version = 0;
  std::size_t agents = 0, episodes = 0;
  if (!(in >> magic >> version >> agents >> episodes) || magic != kQTableMagic) {
    throw std::runtime_error("not a Q-learning model");
  }
  check_version(version, "Q-table");
  // Each table is at least its entry count ("0 "), each entry a key and its values.
  model_payload::check_count(in, agents, model_payload::kMaxAgents, model_payload::kMinBytesPerNumber, "agents");
  std::vector<QTable> tables(agents);
  if (version == kBinaryVersion) {
    expect_line_end(in, "Q-learning model");
    model_payload::BlockReader section(in);
    check_block_count(section, 2 * static_cast<std::uint64_t>(agents), agents, 2);
    for (std::size_t t = 0; t < tables.size(); ++t) {
      const std::vector<std::uint64_t> keys = read_keys(section, t);
      const std::vector<double> values =
          section.exact_vector<double>(kActionCount, keys.size(), "table " + std::to_string(t) + " values");
      tables[t].reserve(keys.size());
      for (std::size_t i = 0; i < keys.size(); ++i) {
        ActionValues q{};
        std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(i * kActionCount), kActionCount, q.begin());
        tables[t].emplace(keys[i], q);
      }
    }
    section.finish(true);
  } else {
    for (QTable& table : tables) {
      std::size_t count = 0;
      if (!(in >> count)) throw std::runtime_error("truncated Q-table");
      model_payload::check_count(in, count, std::numeric_limits<std::size_t>::max(),
                                 (1 + kActionCount) * model_payload::kMinBytesPerNumber, "Q-table entries");
      for (std::size_t i = 0; i < count; ++i) {
        StateKey key = 0;
        ActionValues q{};
        if (!(in >> key)) throw std::runtime_error("truncated Q-table");
        for (double& v : q) {
          if (!(in >> v) || !std::isfinite(v)) throw std::runtime_error("bad Q value");
        }
        table.emplace(key, q);
      }
    }
  }
  tables_ = std::move(tables);
  training_episodes_ = episodes;
}

void RouteQLearningPolicy::save(std::ostream& out) const {
  out << kRouteQTableMagic << ' ' << kBinaryVersion << ' ' << (config_.share_parameters ? 1 : 0) << ' '
      << tables_.size() << ' ' << training_episodes_ << '\n';
  model_payload::BlockWriter section(out, 3 * static_cast<std::uint64_t>(tables_.size()));
  for (const QTable& t : tables_) {
    const std::vector<std::uint64_t> keys = sorted_keys(t);
    std::vector<double> delta;
    std::vector<std::uint32_t> visits;
    delta.reserve(keys.size() * kRouteActionCount);
    visits.reserve(keys.size() * kRouteActionCount);
    for (const std::uint64_t key : keys) {
      const Entry& e = t.at(key);
      delta.insert(delta.end(), e.delta.begin(), e.delta.end());
      visits.insert(visits.end(), e.visits.begin(), e.visits.end());
    }
    section.write(keys.data(), 1, keys.size());
    section.write(delta.data(), kRouteActionCount, keys.size());
    section.write(visits.data(), kRouteActionCount, keys.size());
  }
  section.finish();
}

void RouteQLearningPolicy::load(std::istream& in) {
  std::string magic;
  int version = 0, shared = 0;
  std::size_t count = 0, episodes = 0;
  if (!(in >> magic >> version >> shared >> count >> episodes) || magic != kRouteQTableMagic) {
    throw std::runtime_error("not a route-level Q-learning model");
  }
  check_version(version, "route Q-table");
  if ((shared != 0) != config_.share_parameters) {
    throw std::runtime_error(shared != 0 ? "the model shares one table, this policy wants one per AGV"
                                         : "the model has one table per AGV, this policy shares one");
  }
  if (shared != 0 && count != 1) throw std::runtime_error("a shared model holds exactly one table");
  model_payload::check_count(in, count, model_payload::kMaxAgents, model_payload::kMinBytesPerNumber, "tables");
  std::vector<QTable> tables(count);
  if (version == kBinaryVersion) {
    expect_line_end(in, "route-level Q-learning model");
    model_payload::BlockReader section(in);
    check_block_count(section, 3 * static_cast<std::uint64_t>(count), count, 3);
    for (std::size_t t = 0; t < tables.size(); ++t) {
      const std::vector<std::uint64_t> keys = read_keys(section, t);
      // Each block is allocated only after its header is checked against the bytes left.
      const std::vector<double> delta =
          section.exact_vector<double>(kRouteActionCount, keys.size(), "table " + std::to_string(t) + " values");
      const std::vector<std::uint32_t> visits = section.exact_vector<std::uint32_t>(
          kRouteActionCount, keys.size(), "table " + std::to_string(t) + " visits");
      tables[t].reserve(keys.size());
      for (std::size_t i = 0; i < keys.size(); ++i) {
        Entry e;
        const auto first = static_cast<std::ptrdiff_t>(i * kRouteActionCount);
        std::copy_n(delta.begin() + first, kRouteActionCount, e.delta.begin());
        std::copy_n(visits.begin() + first, kRouteActionCount, e.visits.begin());
        tables[t].emplace(keys[i], e);
      }
    }
    section.finish(true);
  } else {
    for (QTable& t : tables) {
      std::size_t entries = 0;
      if (!(in >> entries)) throw std::runtime_error("truncated Q-table");
      model_payload::check_count(in, entries, std::numeric_limits<std::size_t>::max(),
                                 (1 + 2 * kRouteActionCount) * model_payload::kMinBytesPerNumber,
                                 "Q-table entries");
      for (std::size_t i = 0; i < entries; ++i) {
        std::uint64_t key = 0;
        Entry e;
        if (!(in >> key)) throw std::runtime_error("truncated Q-table");
        for (double& v : e.delta) {
          if (!(in >> v) || !std::isfinite(v)) throw std::runtime_error("bad Q value");
        }
        for (std::uint32_t& n : e.visits) {
          if (!(in >> n)) throw std::runtime_error("bad visit count");
        }
        t.emplace(key, e);
      }
    }
  }
  tables_ = std::move(tables);
  training_episodes_ = episodes;
}

}  // namespace agvsim
