#include "swarm/msg/messages.h"

namespace swarm::msg {

const char* toString(Phase p) {
  switch (p) {
    case Phase::kPlanning:
      return "planning";
    case Phase::kNegotiating:
      return "negotiating";
    case Phase::kFlying:
      return "flying";
    case Phase::kHolding:
      return "holding";
    case Phase::kArrived:
      return "arrived";
    case Phase::kFailed:
      return "failed";
  }
  return "unknown";
}

}  // namespace swarm::msg
