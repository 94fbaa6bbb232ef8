// Validates every manifest under deploy/k8s against the Kubernetes API's
// OpenAPI schemas without a cluster: each YAML document (parsed with the
// `yaml` package, errors and warnings fatal) becomes the kubernetes-models
// class of its apiVersion and kind, whose validate() checks it against the
// schema of that API version (types, enums, required fields, formats; not
// unknown fields: the package's schemas allow them). Also checks that the
// server containers keep --state_dir (UAVTRACK_STATE_DIR) on a writable
// mounted volume.
// Both pinned packages are test oracles only (tests/fixtures/package.json).
//   node k8s_validate.cjs DEPLOY_K8S_DIR
'use strict';

const fs = require('fs');
const path = require('path');
const YAML = require('yaml');

// apiVersion "v1" is kubernetes-models/v1; "apps/v1" kubernetes-models/apps/v1.
function modelClass(apiVersion, kind) {
  let module;
  try {
    module = require(`kubernetes-models/${apiVersion}`);
  } catch (error) {
    throw new Error(`no kubernetes-models module for apiVersion ${apiVersion}: ${error.message}`);
  }
  if (typeof module[kind] !== 'function') throw new Error(`apiVersion ${apiVersion} has no kind ${kind}`);
  return module[kind];
}

function readDocuments(file) {
  const documents = YAML.parseAllDocuments(fs.readFileSync(file, 'utf8'), { prettyErrors: true });
  const objects = [];
  for (const document of documents) {
    const problems = [...document.errors, ...document.warnings];
    if (problems.length > 0) throw new Error(problems.map((p) => p.message).join('; '));
    objects.push(document.toJS());
  }
  return objects;
}

// The pod template's server container keeps UAVTRACK_STATE_DIR on one of
// its volume mounts, writable.
function checkStateDir(object, where) {
  const podSpec = object.spec && object.spec.template && object.spec.template.spec;
  if (!podSpec) return [];
  const server = (podSpec.containers || []).find((c) => c.name === 'server');
  if (!server) return [`${where}: no container named server`];
  const stateDir = ((server.env || []).find((e) => e.name === 'UAVTRACK_STATE_DIR') || {}).value;
  if (!stateDir) return [`${where}: the server container sets no UAVTRACK_STATE_DIR (--state_dir)`];
  const mount = (server.volumeMounts || []).find((m) => m.mountPath === stateDir);
  if (!mount) return [`${where}: nothing is mounted at UAVTRACK_STATE_DIR=${stateDir}`];
  if (mount.readOnly) return [`${where}: ${stateDir} is mounted read-only`];
  const claims = (object.spec.volumeClaimTemplates || []).map((t) => t.metadata.name);
  const volumes = (podSpec.volumes || []).map((v) => v.name);
  if (!claims.includes(mount.name) && !volumes.includes(mount.name)) {
    return [`${where}: the mount at ${stateDir} names no volume or claim template (${mount.name})`];
  }
  return [];
}

function validateFile(file) {
  const problems = [];
  const objects = readDocuments(file);
  if (objects.length === 0) problems.push('no document');
  objects.forEach((object, i) => {
    const where = `${path.basename(file)}#${i} ${object.kind}/${object.metadata && object.metadata.name}`;
    let model;
    try {
      const Model = modelClass(object.apiVersion, object.kind);
      model = new Model(object);
      model.validate();
    } catch (error) {
      problems.push(`${where}: ${error.message}`);
      return;
    }
    if (object.kind === 'Deployment' || object.kind === 'StatefulSet') problems.push(...checkStateDir(object, where));
  });
  return problems;
}

function main() {
  const dir = process.argv[2];
  if (!dir) throw new Error('usage: k8s_validate.cjs DEPLOY_K8S_DIR');
  const files = fs.readdirSync(dir).filter((f) => /\.ya?ml$/.test(f)).sort();
  let failed = 0;
  for (const file of files) {
    let problems;
    try {
      problems = validateFile(path.join(dir, file));
    } catch (error) {
      problems = [error.message];
    }
    for (const problem of problems) console.log(`FAIL: ${file}: ${problem}`);
    if (problems.length === 0) console.log(`ok: ${file}`);
    if (problems.length > 0) failed += 1;
  }
  if (files.length === 0) {
    console.log(`FAIL: no YAML file in ${dir}`);
    failed += 1;
  }
  console.log(`${files.length - failed} passed, ${failed} failed`);
  process.exitCode = failed === 0 ? 0 : 1;
}

main();
