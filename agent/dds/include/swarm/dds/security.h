#pragma once
/// DDS Security (issue 6): the participant properties that switch on Fast DDS's builtin
/// PKI-DH authentication, Access-Permissions access control and AES-GCM-GMAC encryption for
/// one participant's security directory (layout: scripts/make_certs, docs/security.md), and
/// the DDS partitions that bind vehicle ids to identities (issue 15): each identity may publish
/// the swarm topics only in the partition named after its certificate's subject.

#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "swarm/core/types.h"

namespace swarm::dds {

/// Files a security directory must hold, each named by its role in the DDS Security spec.
struct SecurityFiles {
  /// X.509 certificate of the identity CA every swarm participant must be signed by.
  static constexpr const char* kIdentityCa = "identity_ca.pem";
  /// This participant's X.509 certificate (subject CN=vehicle_<id> or CN=monitor).
  static constexpr const char* kCertificate = "cert.pem";
  /// This participant's unencrypted private key (PEM).
  static constexpr const char* kPrivateKey = "key.pem";
  /// X.509 certificate of the CA that signed the governance and permissions documents.
  static constexpr const char* kPermissionsCa = "permissions_ca.pem";
  /// Domain governance document, S/MIME-signed by the permissions CA.
  static constexpr const char* kGovernance = "governance.p7s";
  /// This participant's permissions document, S/MIME-signed by the permissions CA.
  static constexpr const char* kPermissions = "permissions.p7s";
  /// Every file above, in the order they are checked.
  static constexpr std::array<const char*, 6> kAll = {kIdentityCa,    kCertificate, kPrivateKey,
                                                      kPermissionsCa, kGovernance,  kPermissions};
};

/// Throws std::invalid_argument naming the directory, or the first file of SecurityFiles::kAll
/// that is missing, not a regular file or not readable. Contents are checked by Fast DDS when
/// the participant is created.
void validateSecurityDir(const std::string& dir);

/// Sets in `properties` (replacing values an XML profile set) the plugin selection and the file:
/// URIs (absolute paths) of the files in `dir` for the authentication, access control and
/// cryptography plugins. Validates `dir` first (throws like validateSecurityDir).
void addSecurityProperties(const std::string& dir,
                           eprosima::fastrtps::rtps::PropertyPolicy& properties);

/// Every secured reader subscribes in this partition pattern: it matches every writer's
/// partition, so the reader itself decides (by identityMayClaim) whose samples it accepts.
inline constexpr const char* kAnyPartition = "*";

/// The partition a vehicle's writers publish in: "vehicle_<id>", the common name of its
/// certificate, so the permissions grant each vehicle identity exactly its own partition.
std::string vehiclePartition(VehicleId vehicle);

/// The common name (CN) of the certificate in `dir`: the identity this participant proves, and
/// the DDS partition its writers publish in. Throws std::invalid_argument naming the file when
/// it is not a PEM certificate, has no CN, or the CN holds anything but A-Z a-z 0-9 _ (a
/// partition name must not be a pattern).
std::string identityName(const std::string& dir);

/// True when samples for `vehicle` may come from a writer discovered in `writer_partitions`:
/// exactly one partition, the vehicle's own. Access control admits a writer only in the
/// partitions its identity's permissions grant, so this binds each id to one identity.
bool identityMayClaim(const std::vector<std::string>& writer_partitions, VehicleId vehicle);

/// The partitions each remote writer (named by its GUID) was discovered in, and whether they
/// changed since. Access control checks the partitions a writer is discovered with; a later
/// change may not be checked again (a writer already matched stays matched), so a writer whose
/// partitions change is refused from then on. A record outlives the writer's removal and this
/// participant's rejoin: a GUID never changes, so a writer discovered again in other partitions
/// (after a rejoin, or rediscovered while its match was pending) has moved too. Not thread-safe.
class WriterPartitions {
 public:
  enum class Event { kDiscovered, kChanged, kRemoved };

  /// Fast DDS reported `event` for `writer` with `partitions`.
  void report(const std::string& writer, Event event, const std::vector<std::string>& partitions);

  /// Empty when `writer` may speak for `vehicle`; otherwise where it was seen ("vehicle_3",
  /// "vehicle_3, moved to vehicle_2 after discovery", "(never discovered)").
  std::optional<std::string> refusal(const std::string& writer, VehicleId vehicle) const;

 private:
  struct Record {
    std::vector<std::string> names;
    /// The partitions it changed to since discovery, if it did (empty: the default one).
    std::optional<std::vector<std::string>> moved_to;
  };
  std::map<std::string, Record> records_;
};

}  // namespace swarm::dds
