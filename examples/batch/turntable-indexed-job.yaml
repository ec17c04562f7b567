# A turntable split across a Kubernetes Indexed Job: pod k renders shard k of 4
# (`--shard $JOB_COMPLETION_INDEX/4`), writing into one shared volume; `--resume` lets a
# restarted pod skip the frames it already wrote. The union of the shards is, bit for
# bit, the frames of one unsharded run (tests/shards.rs).
#
#   docker build -f examples/batch/Dockerfile -t shade:latest .   # the image (lavapipe inside)
#   kubectl apply -f examples/batch/turntable-indexed-job.yaml
#   kubectl wait --for=condition=complete job/shade-turntable --timeout=1h
#
# `completions` and the N in --shard must agree. The PersistentVolumeClaim must allow
# ReadWriteMany (NFS, CephFS, ...) when pods land on different nodes.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: shade-turntable-frames
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 2Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: shade-turntable
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shade
          image: shade:latest
          imagePullPolicy: IfNotPresent
          command: ["/bin/sh", "-c"]
          args:
            - exec shade render /opt/shade/assets/scenes/all_lights.toml --orbit 120
              -o /frames --shard "${JOB_COMPLETION_INDEX}/4" --resume
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
          volumeMounts:
            - name: frames
              mountPath: /frames
      volumes:
        - name: frames
          persistentVolumeClaim:
            claimName: shade-turntable-frames
