# The StatefulSet's governing Service: headless (no cluster IP), so that each
# replica gets its own DNS name, <pod>.uavtrack-server-headless.<namespace>.
# svc.cluster.local, which it advertises (statefulset.yaml) and which clients
# are sent to for that replica's sessions.
apiVersion: v1
kind: Service
metadata:
  name: uavtrack-server-headless
  labels:
    app.kubernetes.io/name: uavtrack-server-replicas
spec:
  clusterIP: None
  # A replica's name resolves while it starts and drains too: a client sent
  # to the owner of its session can reach it even when it is not ready.
  publishNotReadyAddresses: true
  selector:
    app.kubernetes.io/name: uavtrack-server-replicas
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: grpc
