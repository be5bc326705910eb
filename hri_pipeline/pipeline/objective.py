"""A refinement objective over several criteria: per skill, the weighted sum of the criteria's
predictors (duration in s, energy in J), in the units of the duration (weight 1: seconds)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from hri_pipeline.pipeline.refinement import Predictor


@dataclass(frozen=True)
class WeightedCost:
    """Parameter columns -> sum of weight x prediction over the criteria (picklable)."""

    parts: tuple[tuple[float, Predictor], ...]

    def __call__(self, columns: Mapping[str, np.ndarray]) -> np.ndarray:
        total = None
        for weight, predictor in self.parts:
            part = weight * np.asarray(predictor(columns), dtype=float)
            total = part if total is None else total + part
        return total


def weighted_predictors(by_criterion: Mapping[str, Mapping[str, Predictor]], weights: Mapping[str, float]) -> dict[str, Predictor]:
    """Per skill, the weighted cost of ``weights`` (criterion -> weight) over ``by_criterion``
    (criterion -> skill -> predictor); the plain predictor where one criterion has weight 1."""
    skills = next(iter(by_criterion.values())).keys()
    if len(weights) == 1 and next(iter(weights.values())) == 1.0:
        return dict(by_criterion[next(iter(weights))])
    return {skill: WeightedCost(tuple((w, by_criterion[c][skill]) for c, w in weights.items())) for skill in skills}
