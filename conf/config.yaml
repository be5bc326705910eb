# hri_pipeline: compose a robot, its actions (skill + sampler + feature space), a learner,
# an optimizer, a planner and a scenario. See README.md for the commands.
defaults:
  - robot: pioneer
  - scenario: action_models
  - learner: model_tree
  - classifier: decision_tree
  - optimizer: genetic
  - planner: pyperplan
  - tracking: mlflow
  - executor: local
  - _self_

seed: 0                 # one seed for everything: same seed -> same datasets, models, results
workers: 2              # parallel simulation processes of executor=local (results do not depend on it)
stages: null            # null: the scenario's own stages; e.g. stages=[collect,train]
show_progress: true     # progress bars (episodes done, rate, time left) on stderr
data_dir: data          # local chunk cache for resumable collection
collection:
  chunk_size: 25        # episodes per resumable chunk
  until_stable: false   # paper's criterion: grow the training set until the test MAE stabilises
  batch_episodes: 100   # with until_stable: episodes added per round
  tolerance: 0.03       # with until_stable: relative MAE change counted as stable
  patience: 2           # with until_stable: stable rounds needed
  reuse: auto           # auto: reuse tracked data/models only if config and code match; never: always
                        # collect and train anew; any: reuse whatever matches the config (warns if its code differs)
  strategy: random      # how training episodes are chosen: random (i.i.d. from the action's sampler) or active
                        # (rounds where a bootstrap committee of the learner disagrees most); tests stay random
  active:               # with strategy=active (see README, "Active experience collection")
    initial_episodes: 50  # the first random training episodes, on which the first committee is fitted
    batch_episodes: 25    # episodes chosen per round
    pool_size: 500        # candidate task contexts drawn from the action's sampler per round
    committee_size: 8     # bootstrap models (the run's learner) whose disagreement ranks the candidates
    selection: proportional  # proportional: draw episodes with probability ~ disagreement; greedy: the most disagreed

hydra:
  job:
    chdir: false
  callbacks:
    sweep_summary:      # after a --multirun: one table of its jobs' headline metrics
      _target_: hri_pipeline.pipeline.sweep_summary.SweepSummary
  job_logging:
    root:
      level: WARNING    # the planner logs every search step at INFO
