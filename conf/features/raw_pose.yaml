# Baseline: the raw start and goal poses as features.
_target_: hri_pipeline.features.RawFeatures
parameters: [x, y, phi, v, x_g, y_g, phi_g, v_g]
