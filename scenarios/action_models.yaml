# Learn the robot's duration models and report the paper's Table I rows.
# (conf/scenario links here: scenario files are Hydra options of the `scenario` group.)
defaults:
  - _self_
  - /paper@paper: table_one   # paper: the paper's Table I, printed beside our figures

name: action_models
kind: action_models
stages: [collect, train, report]
actions: null           # null: every action of the robot that has a duration model
failure_models: true    # also learn (or reuse) the failure models of actions that have one
