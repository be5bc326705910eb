# Episodes in `workers` local joblib processes (the default). Results do not depend on it.
_target_: hri_pipeline.executors.LocalExecutor
workers: ${workers}
