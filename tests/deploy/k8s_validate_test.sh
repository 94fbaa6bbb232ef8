#!/usr/bin/env bash
# deploy/k8s against the Kubernetes API schemas, without a cluster
# (k8s_validate.cjs with the pinned kubernetes-models and yaml packages),
# and the same check failing, naming the field, on broken copies of them.
#   k8s_validate_test.sh DEPLOY_K8S_DIR
set -euo pipefail
k8s=${1:?usage: k8s_validate_test.sh DEPLOY_K8S_DIR}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
. "$here/../fixtures/npm_env.sh"
node "$here/k8s_validate.cjs" "$k8s"

broken=$(mktemp -d)
trap 'rm -rf "$broken"' EXIT
sed 's/^  replicas: 1$/  replicas: "one"/' "$k8s/deployment.yaml" >"$broken/deployment.yaml"
sed 's/^  type: ClusterIP$/  type: Clusterip/' "$k8s/service.yaml" >"$broken/service.yaml"
grep -v -e 'name: UAVTRACK_STATE_DIR' -e 'value: "/var/lib/uavtrack"' "$k8s/statefulset.yaml" >"$broken/statefulset.yaml"
if node "$here/k8s_validate.cjs" "$broken" >"$broken/out.txt"; then
  echo "FAIL: broken manifests passed"
  exit 1
fi
for expected in "deployment.yaml#0 Deployment/uavtrack-server: data/spec/replicas must be integer" \
                "service.yaml#0 Service/uavtrack-server: data/spec/type must be equal to one of the allowed values" \
                "StatefulSet/uavtrack-server: the server container sets no UAVTRACK_STATE_DIR"; do
  grep -qF "$expected" "$broken/out.txt" || { echo "FAIL: no '$expected' in:"; cat "$broken/out.txt"; exit 1; }
done
echo "ok: broken copies fail naming what is wrong"
