"""``python -m hri_pipeline``: a thin Hydra shell around the pipeline runner."""

from __future__ import annotations

import os
import sys

import hydra
from omegaconf import DictConfig


@hydra.main(config_path="../conf", config_name="config", version_base="1.3")
def main(cfg: DictConfig) -> None:
    from hri_pipeline.pipeline.runner import main as run_pipeline

    code = run_pipeline(cfg)
    if code:
        sys.exit(code)


if __name__ == "__main__":
    if os.environ.get("PYTHONHASHSEED") != "0":
        # pyperplan breaks ties between equally good plans by Python's string hashing; a fixed
        # hash seed makes plans, and so results, the same in every run.
        os.environ["PYTHONHASHSEED"] = "0"
        os.execv(sys.executable, [sys.executable, "-m", "hri_pipeline", *sys.argv[1:]])
    main()
