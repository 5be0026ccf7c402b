/// Validation of received states (issue 6, hostile input): the heard list a vehicle publishes
/// decides who yields to whom, so a malformed one is rejected before use.

#include <gtest/gtest.h>

#include "swarm/msg/validate.h"

namespace swarm::msg {
namespace {

VehicleState stateOf(std::uint32_t sender, std::vector<std::uint32_t> heard) {
  VehicleState s;
  s.vehicle = VehicleId(sender);
  for (std::uint32_t v : heard) s.heard.push_back(VehicleId(v));
  return s;
}

TEST(ValidateState, HeardListMustAscendOmitTheSenderAndStayWithinItsLimit) {
  EXPECT_EQ(validateState(stateOf(2, {})), "");
  EXPECT_EQ(validateState(stateOf(2, {1, 3, 7})), "");
  EXPECT_EQ(validateState(stateOf(2, {3, 1})), "heard list not strictly ascending");
  EXPECT_EQ(validateState(stateOf(2, {1, 1})), "heard list not strictly ascending");
  EXPECT_EQ(validateState(stateOf(2, {1, 2, 3})), "heard list names the sender");
  ValidationLimits tight;
  tight.max_heard_vehicles = 2;
  EXPECT_EQ(validateState(stateOf(2, {1, 3, 4}), tight), "heard list longer than its limit");
  EXPECT_EQ(validateState(stateOf(2, {1, 3}), tight), "");
}

}  // namespace
}  // namespace swarm::msg
