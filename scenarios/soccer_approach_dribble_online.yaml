# soccer_approach_dribble while the robot keeps learning (beyond the paper): the 100 episodes
# run in 5 blocks of 20; after each block the steps both modes executed are appended to the
# training data of the duration model that predicts them (goto_pose's for the approaches and
# asserted legs, dribble_ball's for the dribbles), the models are refitted and registered as
# new versions, and the next block refines with them (pipeline/online.py). Reported per block:
# the models' MAE on the block's executed steps and refined's improvement over greedy
# (tables/online_blocks.csv, figures/online_error.png). The same as an override of the plain
# scenario: scenario=soccer_approach_dribble +scenario.online=true scenario.oracle.episodes=0
defaults:
  - soccer_approach_dribble
  - _self_

name: soccer_approach_dribble_online
online: {enabled: true, block_episodes: 20}
oracle: {episodes: 0}          # the oracle bounds refinement, not learning: scenario.oracle.episodes=30 turns it on
