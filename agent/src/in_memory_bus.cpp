#include "swarm/agent/in_memory_bus.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "swarm/core/format.h"

namespace swarm::agent {

class InMemoryBus::Endpoint : public Transport {
 public:
  Endpoint(InMemoryBus& bus, VehicleId id) : bus_(bus), id_(id) {}
  void publishTrajectory(const msg::Trajectory& t) override { bus_.deliver(id_, t); }
  void publishState(const msg::VehicleState& s) override { bus_.deliver(id_, s); }
  void publishObstacle(const msg::Obstacle& o) override { bus_.deliver(id_, o); }
  Inbox poll() override {
    bus_.releaseDue();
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

void InMemoryBus::setLatency(double latency_wall_s) {
  if (!(latency_wall_s >= 0.0) || !std::isfinite(latency_wall_s)) {
    throw std::invalid_argument("in-memory bus: latency must be finite and not negative (" +
                                core::fmt(latency_wall_s) + ")");
  }
  if (latency_wall_s > 0.0 && !now_) {
    throw std::invalid_argument("in-memory bus: a latency needs a clock (setClock)");
  }
  latency_wall_s_ = latency_wall_s;
}

void InMemoryBus::send(std::function<void()> hand_over) {
  if (latency_wall_s_ <= 0.0) {
    hand_over();
    return;
  }
  in_flight_.emplace_back(now_() + latency_wall_s_, std::move(hand_over));
}

void InMemoryBus::releaseDue() {
  if (in_flight_.empty()) return;
  const double now = now_();
  while (!in_flight_.empty() && in_flight_.front().first <= now) {
    std::function<void()> hand_over = std::move(in_flight_.front().second);
    in_flight_.pop_front();
    hand_over();
  }
}

void InMemoryBus::sendToOthers(VehicleId from, const std::function<bool(VehicleId)>& include,
                               std::function<void(Inbox&)> put) {
  for (const auto& entry : endpoints_) {
    const VehicleId to = entry.first;
    if (to == from || !include(to)) continue;
    // Looked up when handed over: the endpoint may have left meanwhile.
    send([this, to, put] {
      if (auto e = endpoints_.find(to); e != endpoints_.end()) put(e->second->inbox());
    });
  }
}

void InMemoryBus::deliver(VehicleId from, const msg::Trajectory& t) {
  ++published_;
  latest_[from] = t;
  sendToOthers(
      from, [&](VehicleId to) { return !filter_ || filter_(t, to); },
      [t](Inbox& in) { in.trajectories.push_back(t); });
}

void InMemoryBus::deliver(VehicleId from, const msg::VehicleState& s) {
  sendToOthers(
      from, [](VehicleId) { return true; },
      [this, s](Inbox& in) {
        in.states.push_back(s);
        // Until poll the age field holds the arrival time (poll turns it into the age).
        if (now_) in.state_ages_wall_s.push_back(now_());
      });
}

void InMemoryBus::deliver(VehicleId from, const msg::Obstacle& o) {
  obstacles_[o.id] = o;
  sendToOthers(
      from, [](VehicleId) { return true; }, [o](Inbox& in) { in.obstacles.push_back(o); });
}

}  // namespace swarm::agent
