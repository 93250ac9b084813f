// Model payloads of the MADDPG learners (docs/learning.md, "Model files"):
// MaddpgLearner's networks, and the paper-action and route-level policies
// around them. The container and its header are io/model_file.hpp's.
#include "agvsim/policies/learning/maddpg.hpp"
#include "agvsim/policies/maddpg_policy.hpp"
#include "agvsim/policies/route_maddpg_policy.hpp"

#include "model_payload_limits.hpp"

#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>

namespace agvsim {
namespace learning {
namespace {
constexpr const char* kMaddpgMagic = "agvsim-maddpg";
constexpr int kMaddpgVersion = 1;
}  // namespace

void MaddpgLearner::write(std::ostream& out) const {
  out << kMaddpgMagic << ' ' << kMaddpgVersion << ' ' << agents_ << ' ' << observation_dim_ << ' '
      << action_dim_ << ' ' << (config_.share_parameters ? 1 : 0) << '\n';
  for (const Networks& n : nets_) {
    n.actor.write(out);
    n.critic.write(out);
    n.target_actor.write(out);
    n.target_critic.write(out);
  }
}

void MaddpgLearner::read(std::istream& in) {
  std::string magic;
  int version = 0, shared = 0;
  std::size_t agents = 0;
  Eigen::Index obs = 0, act = 0;
  if (!(in >> magic >> version >> agents >> obs >> act >> shared) || magic != kMaddpgMagic) {
    throw MlpFormatError("not a MADDPG model");
  }
  if (version != kMaddpgVersion) {
    throw MlpFormatError("MADDPG model format version " + std::to_string(version) +
                         " (this build reads " + std::to_string(kMaddpgVersion) + ")");
  }
  if (agents != agents_ || obs != observation_dim_ || act != action_dim_ ||
      (shared != 0) != config_.share_parameters) {
    throw MlpFormatError("the MADDPG model is for " + std::to_string(agents) + " agents with " +
                         std::to_string(obs) + " observations" + (shared ? " (shared)" : "") +
                         ", this policy has " + std::to_string(agents_) + " agents with " +
                         std::to_string(observation_dim_));
  }
  for (Networks& n : nets_) {
    n.actor.read(in);
    n.critic.read(in);
    n.target_actor.read(in);
    n.target_critic.read(in);
  }
}

}  // namespace learning

namespace {
constexpr const char* kRouteMaddpgMagic = "agvsim-route-maddpg";
constexpr int kRouteMaddpgVersion = 1;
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
  // parameter group (one shared, else one per agent), all in the payload.
  model_payload::check_count(in, agents, model_payload::kMaxAgents, 1, "agents");
  const std::size_t joint = agents * static_cast<std::size_t>(observations_.dim() + kActionCount);
  const std::size_t groups = config_.maddpg.share_parameters ? 1 : agents;
  model_payload::check_count(in, 2 * joint * groups, std::numeric_limits<std::size_t>::max(),
                             model_payload::kMinBytesPerNumber, "critic weights for that many agents:");
  in.seekg(start);
  ensure_learner(agents);
  learner_->read(in);
}

void RouteMaddpgPolicy::save(std::ostream& out) const {
  if (learners_.empty()) throw std::logic_error("nothing to save: the policy has not run yet");
  out << kRouteMaddpgMagic << ' ' << kRouteMaddpgVersion << ' ' << (config_.share_parameters ? 1 : 0) << ' ' << learners_.size() << '\n';
  for (const Learner& l : learners_) l.networks->write(out);
}

void RouteMaddpgPolicy::load(std::istream& in) {
  std::string magic;
  int version = 0, shared = 0;
  std::size_t count = 0;
  if (!(in >> magic >> version >> shared >> count) || magic != kRouteMaddpgMagic) {
    throw std::runtime_error("not a route-level MADDPG model");
  }
  if (version != kRouteMaddpgVersion) throw std::runtime_error("route MADDPG format version " + std::to_string(version));
  if ((shared != 0) != config_.share_parameters) {
    throw std::runtime_error(shared != 0 ? "the model shares one actor and critic, this policy wants one per AGV"
                                         : "the model has a learner per AGV, this policy shares one");
  }
  if (count == 0 || (shared != 0 && count != 1)) throw std::runtime_error("bad learner count");
  // Each learner is built before it reads its networks; its critic and
  // target critic alone hold slots x (dim + actions) weights, all in the payload.
  const std::size_t critic_inputs = (config_.critic_neighbours + 1) * static_cast<std::size_t>(dim_ + kRouteActionCount);
  model_payload::check_count(in, count, model_payload::kMaxAgents,
                             2 * critic_inputs * model_payload::kMinBytesPerNumber, "learners");
  learners_.clear();
  ensure_learners(count);
  for (Learner& l : learners_) l.networks->read(in);
}

}  // namespace agvsim
