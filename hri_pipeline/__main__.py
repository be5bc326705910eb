"""``python -m hri_pipeline``: a thin Hydra shell around the pipeline runner."""

from __future__ import annotations

import os
import sys

import hydra
from hydra.errors import HydraException
from omegaconf import DictConfig
from omegaconf.errors import OmegaConfBaseException

CONFIG_ERROR_EXIT = 2
"""Hydra reports its own errors (an unknown ``robot=``, a malformed override) with exit 1;
they are configuration errors, which exit 2 like the pipeline's own."""


@hydra.main(config_path="conf", config_name="config", version_base="1.3")
def main(cfg: DictConfig) -> None:
    from hri_pipeline.pipeline.runner import main as run_pipeline

    code = run_pipeline(cfg)
    if code:
        sys.exit(code)


def cli() -> None:
    """Run ``main``; a Hydra or OmegaConf error that Hydra reported exits 2."""
    try:
        main()
    except SystemExit as stop:
        # Hydra prints the error, then calls sys.exit(1) while handling it: the error is the
        # SystemExit's context.
        if stop.code == 1 and isinstance(stop.__context__, (HydraException, OmegaConfBaseException)):
            sys.exit(CONFIG_ERROR_EXIT)
        raise


if __name__ == "__main__":
    if os.environ.get("PYTHONHASHSEED") != "0":
        # pyperplan breaks ties between equally good plans by Python's string hashing; a fixed
        # hash seed makes plans, and so results, the same in every run.
        os.environ["PYTHONHASHSEED"] = "0"
        os.execv(sys.executable, [sys.executable, "-m", "hri_pipeline", *sys.argv[1:]])
    cli()
