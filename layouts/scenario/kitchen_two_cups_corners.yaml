# kitchen_two_cups in another room layout: table a in the top-left corner against both walls, table b against the right wall.
# Run from the repository: python -m hri_pipeline robot=b21 scenario=kitchen_two_cups_corners hydra.searchpath=[file://$PWD/layouts]
defaults:
  - kitchen_two_cups
  - _self_

name: kitchen_two_cups_corners
task:
  example_belief:               # the middle of the ranges below
    robot: {x: 0.0, y: -2.3}
    table_a: {x: -3.15, y: 2.4}
    table_b: {x: 3.15, y: 0.1}
    cup1: {x: -3.35, y: 2.3}
    cup2: {x: -2.95, y: 2.35}
    spot_b1: {x: 2.95, y: 0.0}
    spot_b2: {x: 3.35, y: 0.05}
  belief_sampler:               # cups and spots stay relative to their tables (as in kitchen_two_cups)
    robot: {x: {low: -1.0, high: 1.0}, y: {low: -2.6, high: -2.0}}
    table_a: {x: {low: -3.25, high: -3.05}, y: {low: 2.3, high: 2.5}}
    table_b: {x: {low: 3.05, high: 3.25}, y: {low: -0.2, high: 0.4}}
