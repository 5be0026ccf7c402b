#pragma once
/// The ONE place converting wire (IDL) types to and from domain types (issue 3).
/// Encoding a domain value that does not fit the wire bounds is a caller bug and throws;
/// decoding never throws: a structurally malformed sample yields an error value, which the
/// transport counts in Inbox::undecodable. Semantic checks (NaN, knot order, counts vs degree)
/// belong to the validator in common, not here.

#include <optional>
#include <string>

#include "swarm.h"
#include "swarm/msg/messages.h"

namespace swarm::dds {

/// Wire format version written by this build; see idl/swarm.idl for the growth rules.
constexpr std::uint16_t kWireFormatVersion = 3;
/// Longest roadmap digest accepted on the wire (digests are short hex strings).
constexpr std::size_t kMaxDigestChars = 128;

/// Outcome of decoding one wire sample: a value, or the reason it was rejected.
template <typename T>
struct Decoded {
  std::optional<T> value;
  std::string error;  ///< empty when value is set
  /// True when decoding succeeded.
  explicit operator bool() const { return value.has_value(); }
};

/// Domain → wire. Throws std::invalid_argument if a sequence or the digest exceeds its bound.
swarm_idl::Trajectory toWire(const msg::Trajectory& t);
/// Domain → wire.
swarm_idl::VehicleState toWire(const msg::VehicleState& s);
/// Domain → wire.
swarm_idl::Obstacle toWire(const msg::Obstacle& o);

/// Wire → domain; rejects version 0, out-of-range enums and oversize sequences.
Decoded<msg::Trajectory> fromWire(const swarm_idl::Trajectory& w);
/// Wire → domain; rejects version 0 and out-of-range enums.
Decoded<msg::VehicleState> fromWire(const swarm_idl::VehicleState& w);
/// Wire → domain; rejects version 0 and out-of-range enums.
Decoded<msg::Obstacle> fromWire(const swarm_idl::Obstacle& w);

}  // namespace swarm::dds
