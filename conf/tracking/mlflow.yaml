# MLflow tracking. MLFLOW_TRACKING_URI, when set, takes precedence over tracking_uri.
tracking_uri: sqlite:///mlflow.db
artifact_root: mlartifacts
experiment: hri_pipeline
