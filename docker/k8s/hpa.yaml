# Scale anisoparamd on CPU: a solve is CPU-bound, so CPU utilisation (of the
# 1-CPU request) tracks load well. Needs the metrics-server.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: anisoparamd
  labels:
    app.kubernetes.io/name: anisoparamd
    app.kubernetes.io/part-of: anisoparam
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: anisoparamd
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
  behavior:
    scaleUp:
      stabilizationWindowSeconds: 0
      policies:
        - type: Pods
          value: 2
          periodSeconds: 30
    scaleDown:
      # Scale in slowly: each removed pod drains for up to 75 s.
      stabilizationWindowSeconds: 300
      policies:
        - type: Pods
          value: 1
          periodSeconds: 60
