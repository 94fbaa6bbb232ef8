# A stable address (uavtrack-server:50051) in front of the Deployment's pod.
apiVersion: v1
kind: Service
metadata:
  name: uavtrack-server
  labels:
    app.kubernetes.io/name: uavtrack-server
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: uavtrack-server
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      # Tells meshes and ingress controllers that this is HTTP/2 gRPC.
      appProtocol: grpc
