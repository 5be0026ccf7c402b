#pragma once
/// Fault injection (issue 6): a Fast DDS transport that passes every received RTPS message up a
/// fixed time late, so tests can run the swarm as if its links had that latency.

#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

#include <chrono>
#include <memory>

namespace swarm::dds {

/// Descriptor of the delaying transport: a Fast DDS ChainingTransport over `low_level` that
/// holds each received message for `delay` on its own delivery thread (the receive thread only
/// queues it), in arrival order. Sending is untouched: a participant delays what it hears, so a
/// message between two delaying participants is late by one delay, not two.
struct DelayTransportDescriptor : eprosima::fastdds::rtps::ChainingTransportDescriptor {
  /// Throws std::invalid_argument for a negative delay or a null low-level descriptor.
  DelayTransportDescriptor(
      std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low_level,
      std::chrono::microseconds delay);

  /// Called by Fast DDS once per participant that installs this descriptor.
  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;

  /// How long every received message is held back.
  std::chrono::microseconds delay;
};

/// The delaying transport over a default UDPv4 transport, as `participantQosFor` installs it
/// when `DdsOptions::inject_delay_ms > 0`.
std::shared_ptr<DelayTransportDescriptor> makeDelayedUdpv4Descriptor(double delay_ms);

}  // namespace swarm::dds
