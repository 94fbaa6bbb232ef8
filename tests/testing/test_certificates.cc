#include "tests/testing/test_certificates.h"

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <memory>

namespace uavtrack::testing_util {
namespace {

using Key = std::unique_ptr<EVP_PKEY, decltype(&EVP_PKEY_free)>;
using Cert = std::unique_ptr<X509, decltype(&X509_free)>;

Key NewKey() { return Key(EVP_EC_gen("P-256"), &EVP_PKEY_free); }

std::string Pem(int (*write)(BIO*, void*), void* object) {
  std::unique_ptr<BIO, decltype(&BIO_free)> bio(BIO_new(BIO_s_mem()), &BIO_free);
  if (!write(bio.get(), object)) return "";
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<size_t>(size));
}

std::string CertPem(X509* cert) {
  return Pem([](BIO* b, void* c) { return PEM_write_bio_X509(b, static_cast<X509*>(c)); }, cert);
}

std::string KeyPem(EVP_PKEY* key) {
  return Pem(
      [](BIO* b, void* k) {
        return PEM_write_bio_PrivateKey(b, static_cast<EVP_PKEY*>(k), nullptr, nullptr, 0, nullptr, nullptr);
      },
      key);
}

bool AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX context;
  X509V3_set_ctx_nodb(&context);
  X509V3_set_ctx(&context, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* extension = X509V3_EXT_conf_nid(nullptr, &context, nid, value);
  if (extension == nullptr) return false;
  const bool added = X509_add_ext(cert, extension, -1) == 1;
  X509_EXTENSION_free(extension);
  return added;
}

// A certificate for `key` named `common_name`, signed by `issuer_key`
// (issuer nullptr: self-signed, a CA).
Cert MakeCert(EVP_PKEY* key, const char* common_name, X509* issuer, EVP_PKEY* issuer_key, long serial,
              const char* subject_alt_names) {
  Cert cert(X509_new(), &X509_free);
  X509_set_version(cert.get(), 2);
  ASN1_INTEGER_set(X509_get_serialNumber(cert.get()), serial);
  X509_gmtime_adj(X509_getm_notBefore(cert.get()), -3600);
  X509_gmtime_adj(X509_getm_notAfter(cert.get()), 24 * 3600);
  X509_set_pubkey(cert.get(), key);
  X509_NAME* name = X509_get_subject_name(cert.get());
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>(common_name), -1, -1,
                             0);
  X509_set_issuer_name(cert.get(), issuer != nullptr ? X509_get_subject_name(issuer) : name);
  X509* signer = issuer != nullptr ? issuer : cert.get();
  bool ok = true;
  if (issuer == nullptr) {
    ok &= AddExtension(cert.get(), signer, NID_basic_constraints, "critical,CA:TRUE");
    ok &= AddExtension(cert.get(), signer, NID_key_usage, "critical,keyCertSign,cRLSign");
  } else {
    ok &= AddExtension(cert.get(), signer, NID_basic_constraints, "critical,CA:FALSE");
    ok &= AddExtension(cert.get(), signer, NID_key_usage, "critical,digitalSignature");
    ok &= AddExtension(cert.get(), signer, NID_ext_key_usage, "serverAuth,clientAuth");
  }
  if (subject_alt_names != nullptr) ok &= AddExtension(cert.get(), signer, NID_subject_alt_name, subject_alt_names);
  ok &= X509_sign(cert.get(), issuer_key != nullptr ? issuer_key : key, EVP_sha256()) > 0;
  if (!ok) cert.reset();
  return cert;
}

}  // namespace

TestPki MakeTestPki() {
  TestPki pki;
  Key ca_key = NewKey(), server_key = NewKey(), client_key = NewKey();
  Key other_ca_key = NewKey(), other_client_key = NewKey();
  if (!ca_key || !server_key || !client_key || !other_ca_key || !other_client_key) return pki;
  Cert ca = MakeCert(ca_key.get(), "uavtrack test CA", nullptr, nullptr, 1, nullptr);
  Cert other_ca = MakeCert(other_ca_key.get(), "someone else's CA", nullptr, nullptr, 1, nullptr);
  if (!ca || !other_ca) return pki;
  Cert server = MakeCert(server_key.get(), "localhost", ca.get(), ca_key.get(), 2, "DNS:localhost,IP:127.0.0.1");
  Cert client = MakeCert(client_key.get(), "ground station", ca.get(), ca_key.get(), 3, nullptr);
  Cert other_client =
      MakeCert(other_client_key.get(), "intruder", other_ca.get(), other_ca_key.get(), 2, nullptr);
  if (!server || !client || !other_client) return pki;
  pki.ca_cert = CertPem(ca.get());
  pki.server_cert = CertPem(server.get());
  pki.server_key = KeyPem(server_key.get());
  pki.client_cert = CertPem(client.get());
  pki.client_key = KeyPem(client_key.get());
  pki.other_ca_cert = CertPem(other_ca.get());
  pki.other_client_cert = CertPem(other_client.get());
  pki.other_client_key = KeyPem(other_client_key.get());
  return pki;
}

}  // namespace uavtrack::testing_util
