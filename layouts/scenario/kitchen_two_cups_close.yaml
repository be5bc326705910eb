# kitchen_two_cups in another room layout: side by side, just over 1 m apart, table b a little further back.
# Run from the repository: python -m hri_pipeline robot=b21 scenario=kitchen_two_cups_close hydra.searchpath=[file://$PWD/layouts]
defaults:
  - kitchen_two_cups
  - _self_

name: kitchen_two_cups_close
task:
  example_belief:               # the middle of the ranges below
    robot: {x: -2.5, y: -2.1}
    table_a: {x: -1.375, y: 1.0}
    table_b: {x: 1.375, y: 1.45}
    cup1: {x: -1.575, y: 0.9}
    cup2: {x: -1.175, y: 0.95}
    spot_b1: {x: 1.175, y: 1.35}
    spot_b2: {x: 1.575, y: 1.4}
  belief_sampler:               # cups and spots stay relative to their tables (as in kitchen_two_cups)
    robot: {x: {low: -3.0, high: -2.0}, y: {low: -2.6, high: -1.6}}
    table_a: {x: {low: -1.45, high: -1.3}, y: {low: 0.9, high: 1.1}}
    table_b: {x: {low: 1.3, high: 1.45}, y: {low: 1.3, high: 1.6}}
