# Episodes as Ray tasks. address: `local` starts a Ray instance in this process with `num_cpus`;
# `auto` (this node's cluster) or `ray://host:10001` joins a running cluster, whose nodes all have
# this package installed. Results are the same as with executor=local.
_target_: hri_pipeline.executors.RayExecutor
address: local
num_cpus: ${workers}    # with address=local: CPUs of the local Ray instance
max_retries: 3          # re-runs of a task whose worker process died
