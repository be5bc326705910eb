# kitchen_two_cups in another room layout: development layout (tuned on, seeds >= 100 only): table a behind table b, offset sideways.
# Run from the repository: python -m hri_pipeline robot=b21 scenario=kitchen_two_cups_dev_behind hydra.searchpath=[file://$PWD/layouts]
defaults:
  - kitchen_two_cups
  - _self_

name: kitchen_two_cups_dev_behind
task:
  example_belief:               # the middle of the ranges below
    robot: {x: -2.0, y: -2.4}
    table_a: {x: -0.3, y: 2.05}
    table_b: {x: 0.5, y: -0.6}
    cup1: {x: -0.5, y: 1.95}
    cup2: {x: -0.1, y: 2.0}
    spot_b1: {x: 0.3, y: -0.7}
    spot_b2: {x: 0.7, y: -0.65}
  belief_sampler:               # cups and spots stay relative to their tables (as in kitchen_two_cups)
    robot: {x: {low: -2.5, high: -1.5}, y: {low: -2.6, high: -2.2}}
    table_a: {x: {low: -0.6, high: 0.0}, y: {low: 1.8, high: 2.3}}
    table_b: {x: {low: 0.2, high: 0.8}, y: {low: -0.8, high: -0.4}}
