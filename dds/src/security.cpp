#include "pursuit/dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>

namespace pursuit::dds {
namespace {

namespace fs = std::filesystem;

// RAII for the OpenSSL handles used here.
struct Free {
  void operator()(BIO* p) const { BIO_free_all(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
  void operator()(X509_STORE_CTX* p) const { X509_STORE_CTX_free(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
template <typename T>
using Owned = std::unique_ptr<T, Free>;

// The last OpenSSL error as text, and the queue emptied.
std::string sslError() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "unknown error";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

Owned<X509> readCertificate(const std::string& path) {
  Owned<BIO> in(BIO_new_file(path.c_str(), "r"));
  if (!in) return nullptr;
  return Owned<X509>(PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr));
}

// "2020-02-01 00:00:00 UTC"
std::string timeText(const ASN1_TIME* t) {
  std::tm tm{};
  if (!t || ASN1_TIME_to_tm(t, &tm) != 1) return "an unreadable date";
  char text[40];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

std::string commonName(X509* cert) {
  char cn[256] = {};
  if (X509_NAME_get_text_by_NID(X509_get_subject_name(cert), NID_commonName, cn, sizeof cn) < 0) return "";
  return cn;
}

// The document signed by the permissions CA, or an error naming the file.
Result<std::string> verifiedDocument(const std::string& path, const std::string& ca_path, X509* ca) {
  Owned<BIO> in(BIO_new_file(path.c_str(), "r"));
  if (!in) return Error{path + ": cannot be read"};
  BIO* content = nullptr;
  Owned<PKCS7> p7(SMIME_read_PKCS7(in.get(), &content));
  Owned<BIO> content_owner(content);
  if (!p7) return Error{path + ": not an S/MIME signed document (" + sslError() + ")"};
  Owned<X509_STORE> store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  Owned<BIO> out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1)
    return Error{path + ": its signature does not verify against " + ca_path + " (" + sslError() +
                 "): the permissions CA of this folder did not sign it"};
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(size));
}

// Whether the permissions hold a <subject_name> with CN=`cn`.
bool hasGrantFor(const std::string& permissions, const std::string& cn) {
  std::size_t at = 0;
  while ((at = permissions.find("<subject_name>", at)) != std::string::npos) {
    const std::size_t end = permissions.find("</subject_name>", at);
    if (end == std::string::npos) return false;
    const std::string subject = permissions.substr(at, end - at);
    const std::size_t c = subject.find("CN=" + cn);
    if (c != std::string::npos) {
      const std::size_t after = c + 3 + cn.size();
      if (after == subject.size() || subject[after] == ',' || subject[after] == ' ') return true;
    }
    at = end;
  }
  return false;
}

}  // namespace

std::string vendorFamily(const std::string& text) {
  if (text.find("cyclonedds") != std::string::npos) return "cyclonedds";
  if (text.find("fastdds") != std::string::npos) return "fastdds";
  return "";
}

namespace {

// The six files of identity `name` under `root` (the layout scripts/make-certs.sh writes).
SecurityFiles filesOf(const fs::path& root, const std::string& name) {
  SecurityFiles files;
  files.identity_ca = (root / "identity_ca.pem").string();
  files.certificate = (root / name / "cert.pem").string();
  files.private_key = (root / name / "key.pem").string();
  files.permissions_ca = (root / "permissions_ca.pem").string();
  files.governance = (root / "governance.p7s").string();
  files.permissions = (root / name / "permissions.p7s").string();
  return files;
}

Status everyFileReadable(const SecurityFiles& files, const std::string& name) {
  std::error_code ec;
  for (const std::string* f : {&files.identity_ca, &files.permissions_ca, &files.governance,
                               &files.certificate, &files.private_key, &files.permissions}) {
    if (!fs::is_regular_file(*f, ec))
      return Error{
          "missing " + *f +
          (f == &files.certificate || f == &files.private_key || f == &files.permissions
               ? " (no identity '" + name + "' there: make-certs.sh --agents lists the agents it certifies)"
               : std::string(" (make the folder with scripts/make-certs.sh)"))};
    if (!std::ifstream(*f)) return Error{*f + " cannot be read"};
  }
  return {};
}

// The certificate against the identity CA, at the current time: what every peer's handshake checks.
Status certificateVerifies(const SecurityFiles& files, X509* ca, X509* cert) {
  Owned<X509_STORE> store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  Owned<X509_STORE_CTX> ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr);
  if (X509_verify_cert(ctx.get()) == 1) return {};
  const int err = X509_STORE_CTX_get_error(ctx.get());
  const std::string reason = X509_verify_cert_error_string(err);
  ERR_clear_error();
  if (err == X509_V_ERR_CERT_HAS_EXPIRED)
    return Error{files.certificate + " expired on " + timeText(X509_get0_notAfter(cert)) +
                 ": make a new one (scripts/make-certs.sh)"};
  if (err == X509_V_ERR_CERT_NOT_YET_VALID)
    return Error{files.certificate + " is not valid before " + timeText(X509_get0_notBefore(cert))};
  if (err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY || err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT ||
      err == X509_V_ERR_CERT_SIGNATURE_FAILURE || err == X509_V_ERR_DEPTH_ZERO_SELF_SIGNED_CERT)
    return Error{files.certificate + " is not signed by the identity CA " + files.identity_ca + " (" +
                 reason + "): a certificate of another CA, which every peer would refuse"};
  return Error{files.certificate + " does not verify against " + files.identity_ca + ": " + reason};
}

// The identity: both certificates read, the key that of the certificate, the certificate signed by the CA.
Status identityHolds(const SecurityFiles& files, Owned<X509>& cert) {
  Owned<X509> ca(readCertificate(files.identity_ca));
  if (!ca) return Error{files.identity_ca + ": not a PEM certificate (" + sslError() + ")"};
  cert = readCertificate(files.certificate);
  if (!cert) return Error{files.certificate + ": not a PEM certificate (" + sslError() + ")"};
  Owned<BIO> in(BIO_new_file(files.private_key.c_str(), "r"));
  Owned<EVP_PKEY> key(in ? PEM_read_bio_PrivateKey(in.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!key) return Error{files.private_key + ": not a PEM private key (" + sslError() + ")"};
  if (X509_check_private_key(cert.get(), key.get()) != 1)
    return Error{files.private_key + " is not the key of " + files.certificate};
  return certificateVerifies(files, ca.get(), cert.get());
}

// The signed documents: governance and permissions signed by the permissions CA, a grant for the subject.
Status permissionsHold(const SecurityFiles& files, X509* cert) {
  Owned<X509> permissions_ca(readCertificate(files.permissions_ca));
  if (!permissions_ca) return Error{files.permissions_ca + ": not a PEM certificate (" + sslError() + ")"};
  if (X509_cmp_current_time(X509_get0_notAfter(permissions_ca.get())) < 0)
    return Error{files.permissions_ca + " expired on " + timeText(X509_get0_notAfter(permissions_ca.get()))};
  auto governance = verifiedDocument(files.governance, files.permissions_ca, permissions_ca.get());
  if (!governance) return governance.error();
  auto permissions = verifiedDocument(files.permissions, files.permissions_ca, permissions_ca.get());
  if (!permissions) return permissions.error();
  const std::string cn = commonName(cert);
  if (!hasGrantFor(permissions.value(), cn))
    return Error{files.permissions + " has no grant for CN=" + cn + ", the subject of " + files.certificate};
  return {};
}

}  // namespace

Result<SecurityFiles> resolveSecurity(const std::string& dir, const std::string& name) {
  const std::string where = "--secure " + dir + ": ";
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    return Error{where + "no such folder (make one with scripts/make-certs.sh --out " + dir + ")"};
  const SecurityFiles files = filesOf(fs::absolute(dir, ec).lexically_normal(), name);
  Owned<X509> cert;
  if (Status readable = everyFileReadable(files, name); !readable)
    return Error{where + readable.error().message};
  if (Status identity = identityHolds(files, cert); !identity) return Error{where + identity.error().message};
  if (Status granted = permissionsHold(files, cert.get()); !granted)
    return Error{where + granted.error().message};
  return files;
}

}  // namespace pursuit::dds
