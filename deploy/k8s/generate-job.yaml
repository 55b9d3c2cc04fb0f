# A Kubernetes Indexed Job that generates one dataset in 16 disjoint shards:
#   kubectl apply -f deploy/k8s/generate-job.yaml
# Each pod writes /data/a9/shard-<index> on the shared volume; JOB_COMPLETION_INDEX gives the
# shard and --shard-count must equal `completions`. A pod restarted by the Job resumes its shard.
apiVersion: batch/v1
kind: Job
metadata:
  name: radcam-generate-a9
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimitPerIndex: 3
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: generate
          image: radcam:latest          # an image with radcam built by ./run build
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec radcam generate --scenario a9-gantry
              --out /data/a9/shard-${JOB_COMPLETION_INDEX}
              --shard auto --shard-count 16
          resources:
            requests: {cpu: "2", memory: 4Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: radcam-data}
