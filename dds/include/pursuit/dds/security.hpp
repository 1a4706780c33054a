// DDS Security (docs/security.md): the files one participant needs, read from a `--secure DIR` that
// scripts/make-certs.sh made, and checked with OpenSSL before DDS starts, because the vendors' handshake
// failures only log. The vendor property names are mapped inside dds/<vendor>/. Pure functions; any thread.
#pragma once

#include <string>

#include "pursuit/core/result.hpp"

namespace pursuit::dds {

// Absolute paths; all empty when the participant runs without security.
struct SecurityFiles {
  std::string identity_ca;     // DIR/identity_ca.pem: signs every participant's certificate
  std::string certificate;     // DIR/NAME/cert.pem
  std::string private_key;     // DIR/NAME/key.pem
  std::string permissions_ca;  // DIR/permissions_ca.pem: signs the two documents
  std::string governance;      // DIR/governance.p7s
  std::string permissions;     // DIR/NAME/permissions.p7s: NAME's grant

  bool enabled() const { return !certificate.empty(); }
};

// The files of identity `name` ("world", "view", "agent-3") in `dir`: every one present and readable, the
// certificate valid now, signed by the identity CA and matching its key, both documents signed by the
// permissions CA, and a grant for the certificate's subject. Else an error that names the file and what
// is wrong with it ("--secure DIR: DIR/agent-3/cert.pem expired on ...").
Result<SecurityFiles> resolveSecurity(const std::string& dir, const std::string& name);

// "fastdds" or "cyclonedds" from a `--version` line or ddsVendor(); empty when neither. Secure runs cannot
// mix them (docs/security.md): the two vendors' PKI-DH handshakes do not complete with each other.
std::string vendorFamily(const std::string& text);

}  // namespace pursuit::dds
