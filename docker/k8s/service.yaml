# A ClusterIP Service in front of the anisoparamd pods. Expose it with your
# ingress controller or a LoadBalancer; its body-size and read-timeout limits
# must allow 256 MB and more than 300 s (see docker/nginx.conf for nginx).
apiVersion: v1
kind: Service
metadata:
  name: anisoparamd
  labels:
    app.kubernetes.io/name: anisoparamd
    app.kubernetes.io/part-of: anisoparam
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: anisoparamd
  ports:
    - name: http
      port: 80
      targetPort: http
      protocol: TCP
