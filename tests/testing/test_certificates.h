// A throwaway public-key infrastructure made in memory for TLS tests: a CA,
// a server certificate for localhost / 127.0.0.1 and a client certificate,
// both signed by the CA, plus a second CA that signed neither. EC P-256
// keys, valid from an hour ago for a day.
#ifndef UAVTRACK_TESTS_TESTING_TEST_CERTIFICATES_H_
#define UAVTRACK_TESTS_TESTING_TEST_CERTIFICATES_H_

#include <string>

namespace uavtrack::testing_util {

struct TestPki {
  std::string ca_cert;  // PEM
  std::string server_cert;
  std::string server_key;
  std::string client_cert;
  std::string client_key;
  std::string other_ca_cert;  // trusted by nobody here
  std::string other_client_cert;  // signed by the other CA
  std::string other_client_key;
};

// Empty strings when OpenSSL fails (the test then fails on them).
TestPki MakeTestPki();

}  // namespace uavtrack::testing_util

#endif  // UAVTRACK_TESTS_TESTING_TEST_CERTIFICATES_H_
