# kitchen_two_cups in another room layout: table a against the right wall, table b near the back wall further left (neither side by side nor in line).
# Run from the repository: python -m hri_pipeline robot=b21 scenario=kitchen_two_cups_wall hydra.searchpath=[file://$PWD/layouts]
defaults:
  - kitchen_two_cups
  - _self_

name: kitchen_two_cups_wall
task:
  example_belief:               # the middle of the ranges below
    robot: {x: -1.0, y: -2.3}
    table_a: {x: 3.15, y: -0.7}
    table_b: {x: -0.9, y: 2.35}
    cup1: {x: 2.95, y: -0.8}
    cup2: {x: 3.35, y: -0.75}
    spot_b1: {x: -1.1, y: 2.25}
    spot_b2: {x: -0.7, y: 2.3}
  belief_sampler:               # cups and spots stay relative to their tables (as in kitchen_two_cups)
    robot: {x: {low: -1.5, high: -0.5}, y: {low: -2.6, high: -2.0}}
    table_a: {x: {low: 3.05, high: 3.25}, y: {low: -0.9, high: -0.5}}
    table_b: {x: {low: -1.2, high: -0.6}, y: {low: 2.2, high: 2.5}}
