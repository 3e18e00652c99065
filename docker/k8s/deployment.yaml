# anisoparamd on Kubernetes: a stateless Deployment (every request is
# independent), probed on /livez and /readyz, with a drain on SIGTERM.
#
#   kubectl apply -f docker/k8s/
#
# The image is docker/Dockerfile's; push it where your cluster pulls from and
# set `image:` below.
#
# Shutdown timeline when a pod is deleted or scaled in:
#   t=0    the pod leaves the Service's endpoints and preStop sleeps 5 s, so
#          that kube-proxy / ingress stop sending it new requests first;
#   t=5    SIGTERM: anisoparamd stops accepting, finishes and answers running
#          and queued jobs for up to ANISOPARAM_GRACE (60 s), then exits 0;
#   t=75   terminationGracePeriodSeconds = 5 (preStop) + 60 (grace) + 10 margin:
#          only then would the kubelet SIGKILL it.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: anisoparamd
  labels:
    app.kubernetes.io/name: anisoparamd
    app.kubernetes.io/part-of: anisoparam
spec:
  # No `replicas:` here: the HorizontalPodAutoscaler (hpa.yaml) owns the
  # count (2 to 10). A replicas field would reset it to that number on every
  # `kubectl apply`, and fight the autoscaler.
  revisionHistoryLimit: 5
  selector:
    matchLabels:
      app.kubernetes.io/name: anisoparamd
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxSurge: 1
      maxUnavailable: 0
  template:
    metadata:
      labels:
        app.kubernetes.io/name: anisoparamd
        app.kubernetes.io/part-of: anisoparam
      annotations:
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      terminationGracePeriodSeconds: 75
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: anisoparamd
          image: anisoparam:latest
          imagePullPolicy: IfNotPresent
          ports:
            - name: http
              containerPort: 8080
              protocol: TCP
          env:
            - name: ANISOPARAM_BIND
              value: "0.0.0.0"
            - name: ANISOPARAM_PORT
              value: "8080"
            # One solver thread per CPU of the limit below (the default would
            # be the node's CPU count).
            - name: ANISOPARAM_WORKERS
              value: "2"
            - name: ANISOPARAM_QUEUE
              value: "64"
            - name: ANISOPARAM_MAX_BODY
              value: 256M
            - name: ANISOPARAM_JOB_TIMEOUT
              value: "300"
            - name: ANISOPARAM_GRACE
              value: "60"
            - name: ANISOPARAM_LOG_FORMAT
              value: json
          resources:
            # Two jobs at a time (ANISOPARAM_WORKERS=2, one per CPU of the
            # limit). Measured peaks of one job (anisoparamd, OBJ body, 256x256
            # grid): 100k vertices 0.11 GB, 1M vertices 0.95-1.02 GB; two 1M jobs
            # at once 1.86 GB. 3Gi holds two 1M-vertex jobs plus about 1 GB of
            # bodies being received. anisoparamd --max-memory defaults to this
            # limit (the cgroup's): what would not fit waits or is refused
            # (503/413), it is not OOM-killed. Raise it with the workers (about
            # 1.1 GB per worker for 1M-vertex patches, ANISOPARAM_MAX_VERTICES).
            # The request is one such job: what a pod needs to be useful.
            requests:
              cpu: "1"
              memory: 1200Mi
            limits:
              cpu: "2"
              memory: 3Gi
          livenessProbe:
            httpGet:
              path: /livez
              port: http
            initialDelaySeconds: 2
            periodSeconds: 10
            timeoutSeconds: 3
            failureThreshold: 3
          # Not ready while the job queue is full or while draining: the
          # Service then sends new requests to the other pods.
          readinessProbe:
            httpGet:
              path: /readyz
              port: http
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 1
            successThreshold: 1
          lifecycle:
            preStop:
              exec:
                command: ["sleep", "5"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
