#include "swarm/agent/rejoin_policy.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace swarm::agent {

void RejoinOptions::validate() const {
  const auto check = [](double v, double min, const char* name) {
    if (!(v >= min) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("rejoin.") + name + " must be finite and at least " +
                                  std::to_string(min) + " (" + std::to_string(v) + ")");
    }
  };
  check(first_after_wall_s, 0.0, "first_after_wall_s");
  check(second_factor, 1.0, "second_factor");
  check(backoff_factor, 1.0, "backoff_factor");
}

RejoinPolicy::RejoinPolicy(RejoinOptions options) : options_(options) { options_.validate(); }

bool RejoinPolicy::due(double now_wall_s, bool first) {
  if (!since_wall_s_) since_wall_s_ = now_wall_s;
  const double wait = options_.first_after_wall_s * (first ? 1.0 : options_.second_factor) *
                      std::pow(options_.backoff_factor, attempts_);
  if (now_wall_s - *since_wall_s_ < wait) return false;
  since_wall_s_ = now_wall_s;
  ++attempts_;
  last_wait_s_ = wait;
  return true;
}

void RejoinPolicy::reset() {
  since_wall_s_.reset();
  attempts_ = 0;
}

std::optional<std::pair<VehicleId, VehicleId>> heardOnlyByOthers(
    const std::vector<std::pair<VehicleId, const std::vector<VehicleId>*>>& heard_lists,
    const std::set<VehicleId>& known, const std::set<VehicleId>& roster,
    std::optional<VehicleId> self) {
  for (const auto& [who, heard] : heard_lists) {
    for (VehicleId v : *heard) {
      if (v == self || roster.count(v) == 0) continue;
      if (known.count(v) == 0) return std::make_pair(v, who);
    }
  }
  return std::nullopt;
}

}  // namespace swarm::agent
