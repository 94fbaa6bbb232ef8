# One uavtrack_server replica. Sessions live in the memory of the replica
# that created them, so this Deployment is for one replica; several are the
# StatefulSet's job (statefulset.yaml), where each replica has an address of
# its own that clients can be sent to.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: uavtrack-server
  labels:
    app.kubernetes.io/name: uavtrack-server
spec:
  replicas: 1
  # A new pod cannot take over the old one's sessions: replace, do not
  # overlap, so clients see one short outage and reconnect.
  strategy:
    type: Recreate
  selector:
    matchLabels:
      app.kubernetes.io/name: uavtrack-server
  template:
    metadata:
      labels:
        app.kubernetes.io/name: uavtrack-server
    spec:
      # Longer than the server's shutdown (UAVTRACK_SHUTDOWN_GRACE, 5 s, plus
      # gRPC's wait for clients, at most the grace again): SIGKILL never cuts
      # the drain of the last scans short.
      terminationGracePeriodSeconds: 20
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        # Volumes (the state directory) are made writable by this group.
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: server
          image: uavtrack:latest
          imagePullPolicy: IfNotPresent
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
          env:
            # The Service's name: what clients are told to dial for this
            # replica's sessions (the listen address 0.0.0.0 is no address
            # to dial).
            - name: UAVTRACK_ADVERTISE_ADDRESS
              value: "uavtrack-server:50051"
            - name: UAVTRACK_ADDRESS
              value: "0.0.0.0:50051"
            - name: UAVTRACK_MAX_SESSIONS
              value: "64"
            - name: UAVTRACK_IDLE_TIMEOUT
              value: "10m"
            - name: UAVTRACK_SHUTDOWN_GRACE
              value: "5s"
            # --state_dir: the sessions' checkpoints, on the volume mounted
            # there below (the root filesystem is read-only), so that a
            # restarted or replaced server serves the same sessions.
            - name: UAVTRACK_STATE_DIR
              value: "/var/lib/uavtrack"
          # Kubernetes' own gRPC probe (1.24+) calls grpc.health.v1.Health/Check;
          # the server answers SERVING for "" and for uavtrack.v1.PerceptionService,
          # and turns NOT_SERVING for both as soon as
          # a shutdown starts, so readiness takes the pod out of the Service
          # before its streams are ended.
          readinessProbe:
            grpc:
              port: 50051
              service: uavtrack.v1.PerceptionService
            periodSeconds: 5
            failureThreshold: 2
          livenessProbe:
            grpc:
              port: 50051
            initialDelaySeconds: 5
            periodSeconds: 10
            failureThreshold: 3
          # Sized from bench/README.md (Load): about 1.4 ms of CPU per 10 Hz
          # scan of 14.5k points (2.4 ms for 20k), so 64 sessions (the
          # max_sessions above) need 64 x 10 x 1.4 ms = 0.9 CPU; memory is
          # 29 MB idle plus about 2.6 MB per session (142 MB at 50), so 64
          # sessions need about 200 MB. The limits leave headroom for
          # 20k-point frames and gRPC's stream buffers under bursts.
          resources:
            requests:
              cpu: "1"
              memory: 256Mi
            limits:
              cpu: "2"
              memory: 512Mi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop:
                - ALL
          # The detector and tracker configs of the clients, for a replay or
          # bridge container added to this pod or run with the same mount
          # (the server itself reads no config file: every session carries
          # its own configs).
          volumeMounts:
            - name: configs
              mountPath: /etc/uavtrack
              readOnly: true
            - name: state
              mountPath: /var/lib/uavtrack
      volumes:
        - name: configs
          configMap:
            name: uavtrack-configs
        # One replica, replaced (Recreate) rather than overlapped: the new
        # pod mounts the claim the old one released (state-claim.yaml).
        - name: state
          persistentVolumeClaim:
            claimName: uavtrack-server-state
