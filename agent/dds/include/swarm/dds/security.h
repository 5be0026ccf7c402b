#pragma once
/// DDS Security (issue 6): the participant properties that switch on Fast DDS's builtin
/// PKI-DH authentication, Access-Permissions access control and AES-GCM-GMAC encryption for
/// one participant's security directory (layout: scripts/make_certs, docs/security.md).

#include <fastdds/rtps/attributes/PropertyPolicy.h>
#include <array>
#include <string>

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

}  // namespace swarm::dds
