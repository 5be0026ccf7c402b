#include "swarm/dds/security.h"

#include <openssl/pem.h>
#include <openssl/x509.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

namespace swarm::dds {
namespace {

namespace fs = std::filesystem;

/// Property prefixes of the builtin plugins (Fast DDS 2.9, DDS Security 1.1 section 9).
constexpr const char* kAuthPrefix = "dds.sec.auth.builtin.PKI-DH.";
constexpr const char* kAccessPrefix = "dds.sec.access.builtin.Access-Permissions.";

[[noreturn]] void fail(const std::string& dir, const std::string& why) {
  throw std::invalid_argument("DdsOptions.security_dir = '" + dir + "': " + why);
}

/// Fast DDS reads "file://" + path; an absolute path keeps it independent of the working dir.
std::string fileUri(const fs::path& dir, const char* file) {
  return "file://" + fs::absolute(dir / file).lexically_normal().string();
}

}  // namespace

void validateSecurityDir(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    fail(dir, "not a directory (create one with scripts/make_certs)");
  }
  for (const char* file : SecurityFiles::kAll) {
    const fs::path path = fs::path(dir) / file;
    if (!fs::exists(path, ec)) {
      fail(dir, std::string("missing ") + file + " (layout: scripts/make_certs)");
    }
    if (!fs::is_regular_file(path, ec)) {
      fail(dir, std::string(file) + " is not a regular file");
    }
    if (!std::ifstream(path).good()) {
      fail(dir, std::string(file) + " is not readable");
    }
  }
}

void addSecurityProperties(const std::string& dir,
                           eprosima::fastrtps::rtps::PropertyPolicy& properties) {
  validateSecurityDir(dir);
  const fs::path d(dir);
  const std::string auth = kAuthPrefix;
  const std::string access = kAccessPrefix;
  const std::vector<std::pair<std::string, std::string>> entries = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", fileUri(d, SecurityFiles::kIdentityCa)},
      {auth + "identity_certificate", fileUri(d, SecurityFiles::kCertificate)},
      {auth + "private_key", fileUri(d, SecurityFiles::kPrivateKey)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", fileUri(d, SecurityFiles::kPermissionsCa)},
      {access + "governance", fileUri(d, SecurityFiles::kGovernance)},
      {access + "permissions", fileUri(d, SecurityFiles::kPermissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  auto& list = properties.properties();
  for (const auto& [name, value] : entries) {
    // Replace a value an XML profile may already have set, so the directory always wins.
    auto it = std::find_if(list.begin(), list.end(),
                           [&name = name](const auto& p) { return p.name() == name; });
    if (it != list.end()) {
      it->value() = value;
    } else {
      list.emplace_back(name, value);
    }
  }
}

std::string vehiclePartition(VehicleId vehicle) {
  return "vehicle_" + std::to_string(vehicle.value());
}

std::string identityName(const std::string& dir) {
  const std::string path = (fs::path(dir) / SecurityFiles::kCertificate).string();
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "r"),
                                                             &std::fclose);
  if (!file) fail(dir, std::string(SecurityFiles::kCertificate) + " is not readable");
  const std::unique_ptr<X509, void (*)(X509*)> cert(
      PEM_read_X509(file.get(), nullptr, nullptr, nullptr), &X509_free);
  if (!cert) fail(dir, std::string(SecurityFiles::kCertificate) + " is not a PEM certificate");
  char cn[256] = {};
  const int length =
      X509_NAME_get_text_by_NID(X509_get_subject_name(cert.get()), NID_commonName, cn, sizeof cn);
  if (length <= 0 || static_cast<std::size_t>(length) >= sizeof cn) {
    fail(dir, std::string(SecurityFiles::kCertificate) + " has no subject common name (CN)");
  }
  const std::string name(cn, static_cast<std::size_t>(length));
  const bool plain = std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
  if (!plain) {
    fail(dir, std::string(SecurityFiles::kCertificate) + " subject CN '" + name +
                  "' may only hold A-Z a-z 0-9 _ (it names a DDS partition)");
  }
  return name;
}

bool identityMayClaim(const std::vector<std::string>& writer_partitions, VehicleId vehicle) {
  return writer_partitions.size() == 1 && writer_partitions.front() == vehiclePartition(vehicle);
}

void WriterPartitions::report(const std::string& writer, Event event,
                              const std::vector<std::string>& partitions) {
  if (event == Event::kRemoved) return;
  const auto [it, inserted] = records_.try_emplace(writer, Record{partitions, std::nullopt});
  if (it->second.moved_to) return;
  if ((inserted && event != Event::kDiscovered) || it->second.names != partitions) {
    it->second.moved_to = partitions;
  }
}

std::optional<std::string> WriterPartitions::refusal(const std::string& writer,
                                                     VehicleId vehicle) const {
  const auto listOf = [](const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "" : ",") + n;
    return out.empty() ? std::string("(default partition)") : out;
  };
  const auto it = records_.find(writer);
  if (it == records_.end()) return "(never discovered)";
  if (!it->second.moved_to) {
    if (identityMayClaim(it->second.names, vehicle)) return std::nullopt;
    return listOf(it->second.names);
  }
  return listOf(it->second.names) + ", moved to " + listOf(*it->second.moved_to) +
         " after discovery";
}

}  // namespace swarm::dds
