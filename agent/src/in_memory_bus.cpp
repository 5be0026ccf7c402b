#include "swarm/agent/in_memory_bus.h"

#include <utility>

namespace swarm::agent {

class InMemoryBus::Endpoint : public Transport {
 public:
  Endpoint(InMemoryBus& bus, VehicleId id) : bus_(bus), id_(id) {}
  void publishTrajectory(const msg::Trajectory& t) override { bus_.deliver(id_, t); }
  void publishState(const msg::VehicleState& s) override { bus_.deliver(id_, s); }
  void publishObstacle(const msg::Obstacle& o) override { bus_.deliver(id_, o); }
  Inbox poll() override {
    Inbox out = std::exchange(inbox_, Inbox{});
    if (bus_.now_) {
      const double now = bus_.now_();
      for (double& arrived : out.state_ages_wall_s) arrived = now - arrived;
    }
    return out;
  }
  bool rejoin() override {
    bus_.replayLatest();
    return true;
  }
  Inbox& inbox() { return inbox_; }

 private:
  InMemoryBus& bus_;
  VehicleId id_;
  Inbox inbox_;
};

InMemoryBus::InMemoryBus() = default;
InMemoryBus::~InMemoryBus() = default;

Transport& InMemoryBus::connect(VehicleId vehicle) {
  auto endpoint = std::make_unique<Endpoint>(*this, vehicle);
  for (const auto& [id, t] : latest_) {
    if (id != vehicle) endpoint->inbox().trajectories.push_back(t);
  }
  for (const auto& [id, o] : obstacles_) endpoint->inbox().obstacles.push_back(o);
  Transport& ref = *endpoint;
  endpoints_[vehicle] = std::move(endpoint);
  return ref;
}

void InMemoryBus::disconnect(VehicleId vehicle) {
  endpoints_.erase(vehicle);
  for (auto& [id, e] : endpoints_) e->inbox().lost_vehicles.push_back(vehicle);
}

void InMemoryBus::leave(VehicleId vehicle) {
  endpoints_.erase(vehicle);
  latest_.erase(vehicle);
}

void InMemoryBus::replayLatest() {
  for (auto& [id, e] : endpoints_) {
    for (const auto& [from, t] : latest_) {
      if (from != id && (!filter_ || filter_(t, id))) e->inbox().trajectories.push_back(t);
    }
  }
}

void InMemoryBus::deliver(VehicleId from, const msg::Trajectory& t) {
  ++published_;
  latest_[from] = t;
  for (auto& [id, e] : endpoints_) {
    if (id != from && (!filter_ || filter_(t, id))) e->inbox().trajectories.push_back(t);
  }
}

void InMemoryBus::deliver(VehicleId from, const msg::VehicleState& s) {
  for (auto& [id, e] : endpoints_) {
    if (id == from) continue;
    e->inbox().states.push_back(s);
    // Until poll the age field holds the arrival time (poll turns it into the age).
    if (now_) e->inbox().state_ages_wall_s.push_back(now_());
  }
}

void InMemoryBus::deliver(VehicleId from, const msg::Obstacle& o) {
  obstacles_[o.id] = o;
  for (auto& [id, e] : endpoints_) {
    if (id != from) e->inbox().obstacles.push_back(o);
  }
}

}  // namespace swarm::agent
