// What every learning routing policy offers beyond RoutingPolicy: switching
// between learning and greedy evaluation, its episode reward, and saving what
// it learnt. The model-file container (header, version, layout check) is
// io/model_file.hpp; a policy writes and reads only its own payload.
#pragma once

#include "agvsim/core/policy.hpp"

#include <istream>
#include <ostream>

namespace agvsim {

class LearningPolicy : public RoutingPolicy {
 public:
  virtual void set_training(bool training) = 0;
  virtual bool training() const = 0;
  // Sum of every AGV's rewards since the last start_run.
  virtual double episode_reward() const = 0;
  // Exploration probability used in the current (or last) episode.
  virtual double exploration_rate() const = 0;
  // Number of AGVs the learnt parameters are for (0 before the first episode).
  virtual std::size_t agent_count() const = 0;
  // Writes / reads the learnt parameters. read throws std::runtime_error when
  // the payload does not fit this policy (another agent count, sizes, version).
  virtual void save(std::ostream& out) const = 0;
  // True when the parameters fit any layout and fleet size (egocentric
  // observations, parameters shared by the fleet): the model file then names
  // neither, and agent_count() is 0.
  virtual bool portable() const { return false; }
  virtual void load(std::istream& in) = 0;
};

}  // namespace agvsim
