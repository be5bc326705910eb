# kitchen_two_cups in another room layout: table a diagonally behind table b (b front right, a back left), 1.3-2.1 m apart across the diagonal gap.
# Run from the repository: python -m hri_pipeline robot=b21 scenario=kitchen_two_cups_diagonal_behind hydra.searchpath=[file://$PWD/layouts]
defaults:
  - kitchen_two_cups
  - _self_

name: kitchen_two_cups_diagonal_behind
task:
  example_belief:               # the middle of the ranges below
    robot: {x: -2.5, y: -2.3}
    table_a: {x: -1.0, y: 1.9}
    table_b: {x: 1.4, y: -0.5}
    cup1: {x: -1.2, y: 1.8}
    cup2: {x: -0.8, y: 1.85}
    spot_b1: {x: 1.2, y: -0.6}
    spot_b2: {x: 1.6, y: -0.55}
  belief_sampler:               # cups and spots stay relative to their tables (as in kitchen_two_cups)
    robot: {x: {low: -3.0, high: -2.0}, y: {low: -2.6, high: -2.0}}
    table_a: {x: {low: -1.3, high: -0.7}, y: {low: 1.7, high: 2.1}}
    table_b: {x: {low: 1.1, high: 1.7}, y: {low: -0.7, high: -0.3}}
