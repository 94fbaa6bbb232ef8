# The Deployment's state directory (--state_dir, UAVTRACK_STATE_DIR): the
# sessions' checkpoints, one small file each, kept across pod replacements.
# ReadWriteOnce is enough: the Deployment runs one replica and replaces it
# (strategy Recreate), so only one pod mounts the claim at a time.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: uavtrack-server-state
  labels:
    app.kubernetes.io/name: uavtrack-server
spec:
  accessModes:
    - ReadWriteOnce
  resources:
    requests:
      storage: 1Gi
