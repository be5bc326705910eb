# kitchen_two_cups in another room layout: table a right behind table b along y, just over 1 m between them.
# Run from the repository: python -m hri_pipeline robot=b21 scenario=kitchen_two_cups_behind hydra.searchpath=[file://$PWD/layouts]
defaults:
  - kitchen_two_cups
  - _self_

name: kitchen_two_cups_behind
task:
  example_belief:               # the middle of the ranges below
    robot: {x: 2.0, y: -2.3}
    table_a: {x: 0.0, y: 2.0}
    table_b: {x: 0.0, y: -0.35}
    cup1: {x: -0.2, y: 1.9}
    cup2: {x: 0.2, y: 1.95}
    spot_b1: {x: -0.2, y: -0.45}
    spot_b2: {x: 0.2, y: -0.4}
  belief_sampler:               # cups and spots stay relative to their tables (as in kitchen_two_cups)
    robot: {x: {low: 1.5, high: 2.5}, y: {low: -2.6, high: -2.0}}
    table_a: {x: {low: -0.3, high: 0.3}, y: {low: 1.8, high: 2.2}}
    table_b: {x: {low: -0.3, high: 0.3}, y: {low: -0.45, high: -0.25}}
