# kitchen_two_cups in another room layout: table a in front of table b and offset: the drive to b goes around a.
# Run from the repository: python -m hri_pipeline robot=b21 scenario=kitchen_two_cups_front hydra.searchpath=[file://$PWD/layouts]
defaults:
  - kitchen_two_cups
  - _self_

name: kitchen_two_cups_front
task:
  example_belief:               # the middle of the ranges below
    robot: {x: -2.8, y: -2.3}
    table_a: {x: 1.1, y: -0.4}
    table_b: {x: -0.9, y: 2.15}
    cup1: {x: 0.9, y: -0.5}
    cup2: {x: 1.3, y: -0.45}
    spot_b1: {x: -1.1, y: 2.05}
    spot_b2: {x: -0.7, y: 2.1}
  belief_sampler:               # cups and spots stay relative to their tables (as in kitchen_two_cups)
    robot: {x: {low: -3.2, high: -2.4}, y: {low: -2.6, high: -2.0}}
    table_a: {x: {low: 0.8, high: 1.4}, y: {low: -0.6, high: -0.2}}
    table_b: {x: {low: -1.2, high: -0.6}, y: {low: 1.9, high: 2.4}}
