# Active vs random experience collection: learning curves MAE(n) of the run's learner on the
# action's random test split (Table I's), for training data collected randomly and actively
# (collection.active.*), and the smallest n at which each reaches the paper's relative MAE.
defaults:
  - _self_
  - /paper@paper: table_one   # paper: the paper's Table I; its relative MAE is the target

name: active_learning
kind: active_learning
stages: [collect, report]
actions:                # robot -> actions compared (a robot not listed: its actions with a paper row)
  pioneer: [goto_pose]
  pioneer_real: [goto_pose]
  powercube: [reach]
episodes: null          # training episodes per strategy (null: the action's n_train, Table I's n)
curve_step: 25          # curves scored at n = 25, 50, 75, ...
