// Model payloads of the Q-learners (docs/learning.md, "Model files"): the
// paper-action tables and the route-level residual tables. The container
// and its header are io/model_file.hpp's.
#include "agvsim/policies/q_learning_policy.hpp"
#include "agvsim/policies/route_q_learning_policy.hpp"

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
constexpr const char* kRouteQTableMagic = "agvsim-route-qlearning";
constexpr int kRouteQTableVersion = 1;
constexpr const char* kQTableMagic = "agvsim-qtables";
constexpr int kQTableVersion = 1;
}  // namespace

void QLearningPolicy::save(std::ostream& out) const {
  out << kQTableMagic << ' ' << kQTableVersion << ' ' << tables_.size() << ' '
      << training_episodes_ << '\n';
  out.precision(17);
  for (const QTable& table : tables_) {
    std::vector<StateKey> keys;
    keys.reserve(table.size());
    for (const auto& [key, q] : table) keys.push_back(key);
    std::sort(keys.begin(), keys.end());
    out << keys.size() << '\n';
    for (StateKey key : keys) {
      out << key;
      for (double v : table.at(key)) out << ' ' << v;
      out << '\n';
    }
  }
}

void QLearningPolicy::load(std::istream& in) {
  std::string magic;
  int version = 0;
  std::size_t agents = 0, episodes = 0;
  if (!(in >> magic >> version >> agents >> episodes) || magic != kQTableMagic) {
    throw std::runtime_error("not a Q-learning model");
  }
  if (version != kQTableVersion) {
    throw std::runtime_error("Q-table format version " + std::to_string(version) +
                             " is not supported (this build reads " +
                             std::to_string(kQTableVersion) + ")");
  }
  // Each table is at least its entry count ("0 "), each entry a key and its values.
  model_payload::check_count(in, agents, model_payload::kMaxAgents, model_payload::kMinBytesPerNumber, "agents");
  std::vector<QTable> tables(agents);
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
  tables_ = std::move(tables);
  training_episodes_ = episodes;
}

void RouteQLearningPolicy::save(std::ostream& out) const {
  out << kRouteQTableMagic << ' ' << kRouteQTableVersion << ' ' << (config_.share_parameters ? 1 : 0) << ' ' << tables_.size() << ' '
      << training_episodes_ << '\n';
  out.precision(17);
  for (const QTable& t : tables_) {
    std::vector<std::uint64_t> keys;
    for (const auto& [key, entry] : t) keys.push_back(key);
    std::sort(keys.begin(), keys.end());
    out << keys.size() << '\n';
    for (const std::uint64_t key : keys) {
      const Entry& e = t.at(key);
      out << key;
      for (const double v : e.delta) out << ' ' << v;
      for (const std::uint32_t n : e.visits) out << ' ' << n;
      out << '\n';
    }
  }
}

void RouteQLearningPolicy::load(std::istream& in) {
  std::string magic;
  int version = 0, shared = 0;
  std::size_t count = 0, episodes = 0;
  if (!(in >> magic >> version >> shared >> count >> episodes) || magic != kRouteQTableMagic) {
    throw std::runtime_error("not a route-level Q-learning model");
  }
  if (version != kRouteQTableVersion) {
    throw std::runtime_error("route Q-table format version " + std::to_string(version) + " is not supported");
  }
  if ((shared != 0) != config_.share_parameters) {
    throw std::runtime_error(shared != 0 ? "the model shares one table, this policy wants one per AGV"
                                         : "the model has one table per AGV, this policy shares one");
  }
  if (shared != 0 && count != 1) throw std::runtime_error("a shared model holds exactly one table");
  model_payload::check_count(in, count, model_payload::kMaxAgents, model_payload::kMinBytesPerNumber, "tables");
  std::vector<QTable> tables(count);
  for (QTable& t : tables) {
    std::size_t entries = 0;
    if (!(in >> entries)) throw std::runtime_error("truncated Q-table");
    model_payload::check_count(in, entries, std::numeric_limits<std::size_t>::max(),
                               (1 + 2 * kRouteActionCount) * model_payload::kMinBytesPerNumber, "Q-table entries");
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
  tables_ = std::move(tables);
  training_episodes_ = episodes;
}

}  // namespace agvsim
