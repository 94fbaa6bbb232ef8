# Scale-out: several uavtrack_server replicas, each owning the sessions it
# created (sessions live in a replica's memory; nothing is shared). Each
# replica advertises its own stable DNS name from the headless Service
# (headless-service.yaml), and CreateSession answers with a session id that
# names that address; the replay, bridge and ground station then connect
# there, and a call for a session made at another replica fails with a
# status naming the owner. Clients may make CreateSession at any replica,
# e.g. through uavtrack-server-headless:50051 (DNS lists every replica).
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: uavtrack-server
  labels:
    app.kubernetes.io/name: uavtrack-server-replicas
spec:
  replicas: 3
  # Must name the headless Service: it is what gives each pod its DNS name.
  serviceName: uavtrack-server-headless
  # Replicas are independent: start and replace them all at once.
  podManagementPolicy: Parallel
  selector:
    matchLabels:
      app.kubernetes.io/name: uavtrack-server-replicas
  template:
    metadata:
      labels:
        app.kubernetes.io/name: uavtrack-server-replicas
    spec:
      # Longer than the server's shutdown (UAVTRACK_SHUTDOWN_GRACE plus
      # gRPC's wait for clients, at most the grace again).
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
            # The downward API: the pod's own name and namespace. They are
            # listed before UAVTRACK_ADVERTISE_ADDRESS because Kubernetes
            # expands $(VAR) only from variables defined earlier in the list.
            - name: POD_NAME
              valueFrom:
                fieldRef:
                  fieldPath: metadata.name
            - name: POD_NAMESPACE
              valueFrom:
                fieldRef:
                  fieldPath: metadata.namespace
            # uavtrack-server-0.uavtrack-server-headless.<ns>.svc.cluster.local:50051:
            # the name that reaches this replica and no other.
            - name: UAVTRACK_ADVERTISE_ADDRESS
              value: "$(POD_NAME).uavtrack-server-headless.$(POD_NAMESPACE).svc.cluster.local:50051"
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
          # grpc.health.v1 probes, as in deployment.yaml.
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
          # Per replica, sized as in deployment.yaml (bench/README.md: about
          # 1.4 ms CPU per 10 Hz scan, 2.6 MB per session; 64 sessions).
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
          # Each replica's own sessions, on its own claim: a replica
          # restarted under the same name serves them again.
          volumeMounts:
            - name: state
              mountPath: /var/lib/uavtrack
  volumeClaimTemplates:
    - metadata:
        name: state
      spec:
        accessModes:
          - ReadWriteOnce
        resources:
          requests:
            storage: 1Gi
