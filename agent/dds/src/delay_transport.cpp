#include "swarm/dds/delay_transport.h"

#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace swarm::dds {
namespace {

namespace frtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::LocatorsIterator;
using eprosima::fastrtps::rtps::octet;
using eprosima::fastrtps::rtps::SenderResource;
using Clock = std::chrono::steady_clock;

/// One received RTPS message waiting for its delivery time.
struct HeldMessage {
  Clock::time_point due;
  frtps::TransportReceiverInterface* receiver;
  std::vector<octet> data;
  Locator_t local;
  Locator_t remote;
};

/// The ChainingTransport that holds received messages (see DelayTransportDescriptor).
///
/// Threads: the low-level transport's receive threads call `receive`, which copies the message
/// into `queue_` and returns at once; `delivery_thread_` alone calls the receivers. Every delay
/// is the same, so arrival order is delivery-time order and `queue_` stays sorted (FIFO).
///
/// Shutdown: Fast DDS unregisters a receiver and then closes its input channel; the overridden
/// `CloseInputChannel` drops that receiver's held messages and waits out a delivery in progress
/// to it, so no message reaches a receiver Fast DDS is about to destroy. The destructor closes
/// the low-level transport (joining its receive threads) before stopping the delivery thread.
class DelayTransport final : public frtps::ChainingTransport {
 public:
  explicit DelayTransport(const DelayTransportDescriptor& descriptor)
      : frtps::ChainingTransport(descriptor),
        descriptor_(descriptor),
        delivery_thread_([this] { deliverLoop(); }) {}

  ~DelayTransport() override {
    low_level_transport_.reset();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    delivery_thread_.join();
  }

  DelayTransport(const DelayTransport&) = delete;
  DelayTransport& operator=(const DelayTransport&) = delete;

  frtps::TransportDescriptorInterface* get_configuration() override { return &descriptor_; }

  bool OpenInputChannel(const Locator_t& loc, frtps::TransportReceiverInterface* receiver,
                        std::uint32_t max_message_size) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      receivers_.emplace(loc, receiver);
    }
    return frtps::ChainingTransport::OpenInputChannel(loc, receiver, max_message_size);
  }

  bool CloseInputChannel(const Locator_t& loc) override {
    const bool closed = low_level_transport_->CloseInputChannel(loc);
    std::unique_lock<std::mutex> lock(mutex_);
    const auto it = receivers_.find(loc);
    if (it == receivers_.end()) {
      return closed;
    }
    frtps::TransportReceiverInterface* const receiver = it->second;
    receivers_.erase(it);
    queue_.erase(
        std::remove_if(queue_.begin(), queue_.end(),
                       [receiver](const HeldMessage& m) { return m.receiver == receiver; }),
        queue_.end());
    delivered_.wait(lock, [this, receiver] { return delivering_to_ != receiver; });
    return closed;
  }

  bool send(SenderResource* low_sender_resource, const octet* send_buffer,
            std::uint32_t send_buffer_size, LocatorsIterator* destination_locators_begin,
            LocatorsIterator* destination_locators_end, const Clock::time_point& timeout) override {
    return low_sender_resource->send(send_buffer, send_buffer_size, destination_locators_begin,
                                     destination_locators_end, timeout);
  }

  void receive(frtps::TransportReceiverInterface* next_receiver, const octet* receive_buffer,
               std::uint32_t receive_buffer_size, const Locator_t& local_locator,
               const Locator_t& remote_locator) override {
    HeldMessage m{Clock::now() + descriptor_.delay, next_receiver,
                  std::vector<octet>(receive_buffer, receive_buffer + receive_buffer_size),
                  local_locator, remote_locator};
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(m));
    }
    wake_.notify_one();
  }

 private:
  /// Delivery thread: waits for the oldest message's due time, then passes it up unlocked.
  void deliverLoop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      if (queue_.empty()) {
        wake_.wait(lock);
        continue;
      }
      const Clock::time_point due = queue_.front().due;
      if (Clock::now() < due) {
        // Re-checked after waking: a channel close may have removed the front meanwhile.
        wake_.wait_until(lock, due);
        continue;
      }
      HeldMessage m = std::move(queue_.front());
      queue_.pop_front();
      delivering_to_ = m.receiver;
      lock.unlock();
      m.receiver->OnDataReceived(m.data.data(), static_cast<std::uint32_t>(m.data.size()), m.local,
                                 m.remote);
      lock.lock();
      delivering_to_ = nullptr;
      delivered_.notify_all();
    }
  }

  DelayTransportDescriptor descriptor_;
  std::mutex mutex_;
  /// Signals the delivery thread: a message was queued, or stop.
  std::condition_variable wake_;
  /// Signals CloseInputChannel: a delivery finished.
  std::condition_variable delivered_;
  std::deque<HeldMessage> queue_;
  /// The receiver of each open input channel, to purge its messages when it closes.
  std::map<Locator_t, frtps::TransportReceiverInterface*> receivers_;
  frtps::TransportReceiverInterface* delivering_to_ = nullptr;
  bool stopping_ = false;
  /// Last member: started once everything it uses is constructed.
  std::thread delivery_thread_;
};

}  // namespace

DelayTransportDescriptor::DelayTransportDescriptor(
    std::shared_ptr<frtps::TransportDescriptorInterface> low_level,
    std::chrono::microseconds delay_us)
    : frtps::ChainingTransportDescriptor(
          low_level ? low_level
                    : throw std::invalid_argument(
                          "DelayTransportDescriptor: the low-level descriptor is null")),
      delay(delay_us) {
  if (delay.count() < 0) {
    throw std::invalid_argument(
        "DelayTransportDescriptor.delay = " + std::to_string(delay.count()) + " us: must be >= 0");
  }
}

frtps::TransportInterface* DelayTransportDescriptor::create_transport() const {
  return new DelayTransport(*this);
}

std::shared_ptr<DelayTransportDescriptor> makeDelayedUdpv4Descriptor(double delay_ms) {
  if (!(delay_ms >= 0.0)) {
    throw std::invalid_argument("inject_delay_ms = " + std::to_string(delay_ms) + ": must be >= 0");
  }
  return std::make_shared<DelayTransportDescriptor>(
      std::make_shared<frtps::UDPv4TransportDescriptor>(),
      std::chrono::microseconds(static_cast<std::int64_t>(delay_ms * 1000.0 + 0.5)));
}

}  // namespace swarm::dds
