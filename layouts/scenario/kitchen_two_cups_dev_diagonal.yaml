# kitchen_two_cups in another room layout: development layout (tuned on, seeds >= 100 only): tables diagonally across the room.
# Run from the repository: python -m hri_pipeline robot=b21 scenario=kitchen_two_cups_dev_diagonal hydra.searchpath=[file://$PWD/layouts]
defaults:
  - kitchen_two_cups
  - _self_

name: kitchen_two_cups_dev_diagonal
task:
  example_belief:               # the middle of the ranges below
    robot: {x: -0.3, y: -2.3}
    table_a: {x: -2.7, y: 1.85}
    table_b: {x: 1.95, y: -1.0}
    cup1: {x: -2.9, y: 1.75}
    cup2: {x: -2.5, y: 1.8}
    spot_b1: {x: 1.75, y: -1.1}
    spot_b2: {x: 2.15, y: -1.05}
  belief_sampler:               # cups and spots stay relative to their tables (as in kitchen_two_cups)
    robot: {x: {low: -0.8, high: 0.2}, y: {low: -2.6, high: -2.0}}
    table_a: {x: {low: -3.0, high: -2.4}, y: {low: 1.5, high: 2.2}}
    table_b: {x: {low: 1.6, high: 2.3}, y: {low: -1.2, high: -0.8}}
