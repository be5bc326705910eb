# Exhaustive grid (low dimensions only).
_target_: hri_pipeline.optimization.grid.GridOptimizer
