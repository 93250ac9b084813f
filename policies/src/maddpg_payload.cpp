// Model payloads of the MADDPG learners (docs/learning.md, "Model files"):
// MaddpgLearner's networks, and the paper-action and route-level policies
// around them. The container and its header are io/model_file.hpp's.
//
// Version 2 (written): the text line "agvsim-maddpg 2 AGENTS OBS ACT SHARED"
// and one binary section (model_payload_blocks.hpp) holding, per parameter
// group (one when shared, else one per agent), the actor, critic, target
// actor and target critic, each as its layer widths (u64, L x 1) and then
// W0, b0, W1, b1, ... (f32, out x in and out x 1). Version 1 (read): the
// same networks as text (Mlp::write), shortest round-trip digits.
#include "agvsim/policies/learning/maddpg.hpp"
#include "agvsim/policies/maddpg_policy.hpp"
#include "agvsim/policies/route_maddpg_policy.hpp"

#include "model_payload_blocks.hpp"
#include "model_payload_limits.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace agvsim {
namespace learning {
namespace {
constexpr const char* kMaddpgMagic = "agvsim-maddpg";
constexpr int kMaddpgTextVersion = 1;
constexpr int kMaddpgVersion = 2;
constexpr std::array<const char*, 4> kNetworkNames = {"actor", "critic", "target actor", "target critic"};

std::uint64_t blocks_of(const Mlp& net) { return 1 + 2 * static_cast<std::uint64_t>(net.layer_count()); }

void write_blocks(model_payload::BlockWriter& out, const Mlp& net) {
  std::vector<std::uint64_t> dims(net.layer_dims().begin(), net.layer_dims().end());
  out.write(dims.data(), dims.size(), 1);
  for (const auto& block : net.parameters()) {
    out.write(block.data(), static_cast<std::uint64_t>(block.rows()), static_cast<std::uint64_t>(block.cols()));
  }
}

// Reads into the network's own parameters: the widths must be the network's.
void read_blocks(model_payload::BlockReader& in, Mlp& net, const std::string& name) {
  const std::uint64_t start = in.offset();
  const std::vector<std::uint64_t> dims = in.column<std::uint64_t>(model_payload::kMaxLayers, name + " layer widths");
  const std::vector<Eigen::Index>& mine = net.layer_dims();
  if (!std::equal(dims.begin(), dims.end(), mine.begin(), mine.end(),
                  [](std::uint64_t a, Eigen::Index b) { return a == static_cast<std::uint64_t>(b); })) {
    model_payload::BlockReader::fail(start, fmt::format("{}: layer widths {} in the file, the policy's network has {}",
                                                        name, fmt::join(dims, "-"), fmt::join(mine, "-")));
  }
  auto& blocks = net.parameters();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    in.exact(blocks[b].data(), static_cast<std::uint64_t>(blocks[b].rows()),
             static_cast<std::uint64_t>(blocks[b].cols()), fmt::format("{} {}{}", name, b % 2 == 0 ? 'W' : 'b', b / 2));
  }
}

}  // namespace

void MaddpgLearner::write(std::ostream& out) const {
  out << kMaddpgMagic << ' ' << kMaddpgVersion << ' ' << agents_ << ' ' << observation_dim_ << ' '
      << action_dim_ << ' ' << (config_.share_parameters ? 1 : 0) << '\n';
  std::uint64_t blocks = 0;
  for (const Networks& n : nets_) blocks += blocks_of(n.actor) + blocks_of(n.critic) + blocks_of(n.target_actor) +
                                            blocks_of(n.target_critic);
  model_payload::BlockWriter section(out, blocks);
  for (const Networks& n : nets_) {
    for (const Mlp* net : {&n.actor, &n.critic, &n.target_actor, &n.target_critic}) write_blocks(section, *net);
  }
  section.finish();
}

void MaddpgLearner::read(std::istream& in) {
  std::string magic;
  int version = 0, shared = 0;
  std::size_t agents = 0;
  Eigen::Index obs = 0, act = 0;
  if (!(in >> magic >> version >> agents >> obs >> act >> shared) || magic != kMaddpgMagic) {
    throw MlpFormatError("not a MADDPG model");
  }
  if (version < kMaddpgTextVersion || version > kMaddpgVersion) {
    throw MlpFormatError("MADDPG model format version " + std::to_string(version) +
                         (version > kMaddpgVersion ? " is newer than" : " is not one") + " this agvsim reads (" +
                         std::to_string(kMaddpgTextVersion) + " to " + std::to_string(kMaddpgVersion) + ")");
  }
  if (agents != agents_ || obs != observation_dim_ || act != action_dim_ ||
      (shared != 0) != config_.share_parameters) {
    throw MlpFormatError("the MADDPG model is for " + std::to_string(agents) + " agents with " +
                         std::to_string(obs) + " observations" + (shared ? " (shared)" : "") +
                         ", this policy has " + std::to_string(agents_) + " agents with " +
                         std::to_string(observation_dim_));
  }
  if (version == kMaddpgTextVersion) {
    for (Networks& n : nets_) {
      n.actor.read(in);
      n.critic.read(in);
      n.target_actor.read(in);
      n.target_critic.read(in);
    }
    return;
  }
  if (in.get() != '\n') throw MlpFormatError("MADDPG model: no line end before the binary section");
  try {
    model_payload::BlockReader section(in);
    std::uint64_t expected = 0;
    for (const Networks& n : nets_) expected += blocks_of(n.actor) + blocks_of(n.critic) + blocks_of(n.target_actor) +
                                                blocks_of(n.target_critic);
    if (section.declared_blocks() != expected) {
      model_payload::BlockReader::fail(
          section.offset() - 8,
          fmt::format("the section declares {} blocks, this policy's {} parameter group(s) of 4 networks of {} "
                      "layers have {}",
                      section.declared_blocks(), nets_.size(), nets_.front().actor.layer_count(), expected));
    }
    for (std::size_t g = 0; g < nets_.size(); ++g) {
      Networks& n = nets_[g];
      Mlp* const group[] = {&n.actor, &n.critic, &n.target_actor, &n.target_critic};
      for (std::size_t k = 0; k < 4; ++k) {
        const std::string name =
            config_.share_parameters ? kNetworkNames[k] : fmt::format("agent {} {}", g, kNetworkNames[k]);
        read_blocks(section, *group[k], name);
      }
    }
    // Several learners may follow one another in a payload (route-level
    // MADDPG without sharing): the section ends at the last block, not at
    // the payload's end; the caller checks for trailing bytes.
    section.finish(false);
  } catch (const model_payload::FormatError& e) {
    throw MlpFormatError(e.what());
  }
}

}  // namespace learning

namespace {
constexpr const char* kRouteMaddpgMagic = "agvsim-route-maddpg";
constexpr int kRouteMaddpgTextVersion = 1;
constexpr int kRouteMaddpgVersion = 2;

// Throws unless nothing but whitespace (a text payload's last line end) follows.
void expect_end(std::istream& in, const char* what) {
  const std::size_t left = model_payload::bytes_left(in);
  if (left == 0) return;
  constexpr std::size_t kMaxTrailingWhitespace = 4096;
  std::string rest(std::min(left, kMaxTrailingWhitespace), '\0');
  in.read(rest.data(), static_cast<std::streamsize>(rest.size()));
  if (left > kMaxTrailingWhitespace || rest.find_first_not_of(" \n\r\t") != std::string::npos) {
    throw std::runtime_error(std::string(what) + ": " + std::to_string(left) + " bytes after the last network");
  }
}
}  // namespace

void MaddpgPolicy::save(std::ostream& out) const {
  if (!learner_) throw std::logic_error("nothing to save: the policy has not run yet");
  learner_->write(out);
}

void MaddpgPolicy::load(std::istream& in) {
  std::string magic;
  std::size_t agents = 0;
  const auto start = in.tellg();
  int version = 0;
  if (!(in >> magic >> version >> agents)) throw std::runtime_error("not a MADDPG model");
  // The learner is built for `agents` before it reads its networks, and
  // each critic sees the joint observation and action of every agent: the
  // critic and its target hold at least agents x (obs + act) weights per
  // parameter group (one shared, else one per agent), all in the payload
  // (as text, at least 2 bytes a number; as binary, 4).
  model_payload::check_count(in, agents, model_payload::kMaxAgents, 1, "agents");
  const std::size_t joint = agents * static_cast<std::size_t>(observations_.dim() + kActionCount);
  const std::size_t groups = config_.maddpg.share_parameters ? 1 : agents;
  model_payload::check_count(in, 2 * joint * groups, std::numeric_limits<std::size_t>::max(),
                             model_payload::kMinBytesPerNumber, "critic weights for that many agents:");
  in.seekg(start);
  ensure_learner(agents);
  learner_->read(in);
  expect_end(in, "MADDPG model");
}

void RouteMaddpgPolicy::save(std::ostream& out) const {
  if (learners_.empty()) throw std::logic_error("nothing to save: the policy has not run yet");
  out << kRouteMaddpgMagic << ' ' << kRouteMaddpgVersion << ' ' << (config_.share_parameters ? 1 : 0) << ' '
      << learners_.size() << '\n';
  for (const Learner& l : learners_) l.networks->write(out);
}

void RouteMaddpgPolicy::load(std::istream& in) {
  std::string magic;
  int version = 0, shared = 0;
  std::size_t count = 0;
  if (!(in >> magic >> version >> shared >> count) || magic != kRouteMaddpgMagic) {
    throw std::runtime_error("not a route-level MADDPG model");
  }
  if (version < kRouteMaddpgTextVersion || version > kRouteMaddpgVersion) {
    throw std::runtime_error("route MADDPG format version " + std::to_string(version) +
                             (version > kRouteMaddpgVersion ? " is newer than" : " is not one") +
                             " this agvsim reads (" + std::to_string(kRouteMaddpgTextVersion) + " to " +
                             std::to_string(kRouteMaddpgVersion) + ")");
  }
  if ((shared != 0) != config_.share_parameters) {
    throw std::runtime_error(shared != 0 ? "the model shares one actor and critic, this policy wants one per AGV"
                                         : "the model has a learner per AGV, this policy shares one");
  }
  if (count == 0 || (shared != 0 && count != 1)) throw std::runtime_error("bad learner count");
  // Each learner is built before it reads its networks; its critic and
  // target critic alone hold slots x (dim + actions) weights, all in the payload.
  const std::size_t critic_inputs =
      (config_.critic_neighbours + 1) * static_cast<std::size_t>(dim_ + kRouteActionCount);
  model_payload::check_count(in, count, model_payload::kMaxAgents,
                             2 * critic_inputs * model_payload::kMinBytesPerNumber, "learners");
  learners_.clear();
  ensure_learners(count);
  for (Learner& l : learners_) l.networks->read(in);
  expect_end(in, "route-level MADDPG model");
}

}  // namespace agvsim
