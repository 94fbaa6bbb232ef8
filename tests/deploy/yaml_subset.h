// A strict reader of the subset of YAML the deployment files are written in,
// so that the tests can check them without a YAML library (Debian's
// python3-yaml is not a build dependency, and a fresh CI machine may lack
// python3 altogether): block mappings and sequences, plain, single- and
// double-quoted scalars, literal block scalars (`|`, `|-`), comments and
// `---` between documents. Anything outside that subset (flow collections,
// anchors, tags, tabs in indentation, a key twice in one mapping, a line
// indented where nothing can start) is an error, never guessed at: what it
// accepts is valid YAML with the same meaning as a full parser's, except
// that every scalar stays a string (50051 is "50051").
#ifndef UAVTRACK_TESTS_DEPLOY_YAML_SUBSET_H_
#define UAVTRACK_TESTS_DEPLOY_YAML_SUBSET_H_

#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace uavtrack::testing_util {

struct YamlNode {
  enum class Kind { kScalar, kMap, kSeq };
  Kind kind = Kind::kScalar;
  std::string scalar;
  std::vector<std::pair<std::string, YamlNode>> map;  // in file order
  std::vector<YamlNode> seq;

  // The value of `key` in a mapping; nullptr when absent or not a mapping.
  const YamlNode* Get(absl::string_view key) const;
  // Get along a dotted path of keys, "spec.template.spec"; numbers index
  // sequences, "containers.0.ports".
  const YamlNode* At(absl::string_view path) const;
  // The scalar at `path`, or "" when there is none.
  std::string ScalarAt(absl::string_view path) const;
};

// Every document of `text`. Errors name the line (1-based).
absl::StatusOr<std::vector<YamlNode>> ParseYamlSubset(absl::string_view text);

}  // namespace uavtrack::testing_util

#endif  // UAVTRACK_TESTS_DEPLOY_YAML_SUBSET_H_
