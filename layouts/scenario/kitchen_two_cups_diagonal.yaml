# kitchen_two_cups in another room layout: table a low on the left, table b high on the right: the drives cross the room diagonally.
# Run from the repository: python -m hri_pipeline robot=b21 scenario=kitchen_two_cups_diagonal hydra.searchpath=[file://$PWD/layouts]
defaults:
  - kitchen_two_cups
  - _self_

name: kitchen_two_cups_diagonal
task:
  example_belief:               # the middle of the ranges below
    robot: {x: 0.0, y: 1.25}
    table_a: {x: -2.3, y: -1.05}
    table_b: {x: 2.0, y: 1.9}
    cup1: {x: -2.5, y: -1.15}
    cup2: {x: -2.1, y: -1.1}
    spot_b1: {x: 1.8, y: 1.8}
    spot_b2: {x: 2.2, y: 1.85}
  belief_sampler:               # cups and spots stay relative to their tables (as in kitchen_two_cups)
    robot: {x: {low: -0.5, high: 0.5}, y: {low: 1.0, high: 1.5}}
    table_a: {x: {low: -2.6, high: -2.0}, y: {low: -1.3, high: -0.8}}
    table_b: {x: {low: 1.6, high: 2.4}, y: {low: 1.6, high: 2.2}}
