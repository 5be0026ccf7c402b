#pragma once
/// One sender per vehicle id: each id is bound to the sender (a DDS participant, named by its
/// GUID prefix) that first published under it, and a second sender claiming the same id while
/// the first is alive is refused. A vehicle that said it arrived or failed keeps its binding
/// when it leaves in order, so nobody can speak for it afterwards; a lost one (liveliness
/// expired: killed, hung, cut off) frees its id for its restarted process. The transport applies it
/// to every received sample, so the vehicles and the monitor hold only what the bound sender of
/// each vehicle published. Under DDS Security a sender proven to be the vehicle's identity takes
/// the id over at once (handOver: a rejoined vehicle's new participant). Free of middleware:
/// senders are opaque names. Not thread-safe: the transport's mailbox guards it.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "swarm/core/types.h"
#include "swarm/msg/messages.h"

namespace swarm::agent {

/// Binds vehicle ids to senders; keeps the latest trajectory each refused sender claimed so a
/// restarted vehicle's new sender is heard as soon as the old one's liveliness is lost.
class SenderBinding {
 public:
  /// True when `sender` may speak for `vehicle`: it is bound to it, or the id was free and is
  /// now bound to it.
  bool claim(VehicleId vehicle, const std::string& sender) {
    if (superseded(vehicle, sender)) return false;
    const auto [it, inserted] = bound_.try_emplace(vehicle, sender);
    if (!inserted && it->second != sender) return false;
    pending_.erase(vehicle);
    return true;
  }

  /// `sender`, proven by DDS Security to be `vehicle`'s own identity, replaces the bound sender
  /// of `vehicle` at once: a vehicle that rejoined the domain publishes from a new participant
  /// while its old one may linger until its lease. The replaced sender stays refused for the id,
  /// so two participants of one identity cannot take turns. False if `sender` was replaced
  /// itself (it stays refused).
  bool handOver(VehicleId vehicle, const std::string& sender) {
    if (superseded(vehicle, sender)) return false;
    const auto it = bound_.find(vehicle);
    if (it != bound_.end() && it->second != sender) {
      superseded_.insert({vehicle, it->second});
      it->second = sender;
    } else {
      bound_.insert_or_assign(vehicle, sender);
    }
    pending_.erase(vehicle);
    finished_.erase(vehicle);
    heard_s_.erase(vehicle);
    return true;
  }

  /// True when `sender` was replaced as `vehicle`'s sender by handOver.
  bool superseded(VehicleId vehicle, const std::string& sender) const {
    return superseded_.count({vehicle, sender}) > 0;
  }

  /// Keeps `t`, refused from `sender` (its writer named `writer`), as the candidate for its id
  /// when the bound sender goes.
  void keepRefused(const msg::Trajectory& t, const std::string& sender, const std::string& writer) {
    pending_.insert_or_assign(t.vehicle, Pending{sender, writer, t});
  }

  /// The bound sender of `vehicle` said it arrived or failed (see the class comment).
  void markFinished(VehicleId vehicle) { finished_[vehicle] = true; }

  /// A sample of `vehicle` from its bound sender was accepted at now_s (any monotonic clock).
  void heard(VehicleId vehicle, double now_s) { heard_s_[vehicle] = now_s; }

  /// The sender bound to `vehicle`, when nothing of it was accepted for silence_s up to now_s
  /// and it did not say it finished: as good as lost, so another sender's claim may release it
  /// (release(), not orderly). Fast DDS 2.9 can miss a killed writer's liveliness loss with
  /// several writers per participant; the dead participant then lingered until its lease
  /// expired, and a vehicle restarted at once was refused that long (Faults, with a 120 s lease).
  std::optional<std::string> silentSender(VehicleId vehicle, double now_s, double silence_s) const {
    const auto bound = bound_.find(vehicle);
    const auto heard = heard_s_.find(vehicle);
    const auto finished = finished_.find(vehicle);
    if (bound == bound_.end() || heard == heard_s_.end() ||
        (finished != finished_.end() && finished->second) || now_s - heard->second <= silence_s) {
      return std::nullopt;
    }
    return bound->second;
  }

  /// The sender bound to `vehicle`, if any.
  std::optional<std::string> boundTo(VehicleId vehicle) const {
    const auto it = bound_.find(vehicle);
    if (it == bound_.end()) return std::nullopt;
    return it->second;
  }

  /// What releasing a sender did to one of its vehicles.
  struct Release {
    VehicleId vehicle;
    /// The latest trajectory a refused sender claimed for it: that sender is bound now and the
    /// trajectory is to be delivered. Empty: the id is free and the vehicle is lost.
    std::optional<msg::Trajectory> successor;
    std::string successor_writer;  ///< the writer of `successor`
  };

  /// `sender` lost liveliness (`orderly` false) or left in order: its ids are free again, or
  /// bound at once to the latest refused claimant (a restarted vehicle publishing from a new
  /// participant). An orderly leave keeps the ids of vehicles that said they finished.
  std::vector<Release> release(const std::string& sender, bool orderly) {
    std::vector<Release> out;
    for (auto it = bound_.begin(); it != bound_.end();) {
      if (it->second != sender || (orderly && finished_[it->first])) {
        ++it;
        continue;
      }
      finished_.erase(it->first);
      heard_s_.erase(it->first);
      Release r{it->first, std::nullopt, {}};
      const auto p = pending_.find(it->first);
      if (p != pending_.end() && p->second.sender != sender) {
        it->second = p->second.sender;
        r.successor = std::move(p->second.trajectory);
        r.successor_writer = std::move(p->second.writer);
        pending_.erase(p);
        ++it;
      } else {
        it = bound_.erase(it);
      }
      out.push_back(std::move(r));
    }
    return out;
  }

 private:
  /// A refused claim kept for when the bound sender goes.
  struct Pending {
    std::string sender;
    std::string writer;
    msg::Trajectory trajectory;
  };
  std::map<VehicleId, std::string> bound_;
  std::map<VehicleId, Pending> pending_;
  std::map<VehicleId, bool> finished_;
  std::map<VehicleId, double> heard_s_;  ///< last accepted sample of the bound sender
  std::set<std::pair<VehicleId, std::string>> superseded_;  ///< replaced by handOver
};

}  // namespace swarm::agent
