# navigate (B21, kitchen): goto_pose around the known tables. A path planner finds a
# collision-free path (around the tables, inside the room, arriving straight along the goal
# heading), the base follows it (pure pursuit, turning in place where the path turns away
# sharply) and docks with goto_pose's controller. Touching a table is a failure (collision);
# a goal no path reaches fails at once (unreachable). See hri_pipeline/skills/navigate.py.
defaults:
  - /features@features: path
  - _self_

name: navigate
failure_model: true     # which goals no path reaches, which drives touch a table or time out
skill:
  _target_: hri_pipeline.skills.navigate.Navigate
  planner: ???          # the robot's path planner (robot.navigation), as the features'
  goto_pose: ???        # the docking controller: goto_pose with the robot's limits
  pursuit:              # following the path (hri_pipeline/skills/path_following.py)
    _target_: hri_pipeline.skills.path_following.PursuitSettings
    lookahead_m: 0.5          # pursue the point this far ahead along the path
    turn_in_place_rad: 0.8    # stop and turn in place where the path turns away more ...
    resume_rad: 0.5           # ... until facing it within this (set on development drives, seeds 100-104)
    corner_cut_m: 0.15        # corners are taken no faster than cutting them by this
    handover_m: 0.45          # goto_pose's controller docks over the path's last metres when lined up on it
    creep_mps: 0.1            # slowest driving speed short of the goal
  timeout_s: 40.0
n_train: 2200           # paper Table I (B21 goToPose): 2200 episodes
sampler:                # random layouts of two tables anywhere in the room (the planner rejects
  table_a_x: {low: -3.25, high: 3.25}   # overlapping ones and ones closer than 1 m: redrawn), a
  table_a_y: {low: -1.6, high: 2.5}     # start around the front of table b (its stand poses and
  table_b_x: {like: table_a_x}          # further out, any heading), the goal a stand pose at
  table_b_y: {like: table_a_y}          # table a (as `near` in pddl/kitchen/bindings.yaml)
  x: {plus: table_b_x, low: -2.0, high: 2.0}
  y: {plus: table_b_y, low: -2.5, high: -0.55}
  phi: {low: -3.14159, high: 3.14159}
  v: {value: 0.0}                        # kitchen drives start at rest
  x_g: {plus: table_a_x, low: -0.8, high: 0.8}
  y_g: {plus: table_a_y, low: -1.1, high: -0.6}
  phi_g: {low: 0.5708, high: 2.5708}     # pi/2 +- 1.0: turned towards the table
plot:                   # paper Fig. 5: predicted time over the arrival heading, stand to stand
  vary: phi_g           # (the default layout: table a at (-2, 1.5), table b at (2, 1.5))
  label: phi_g
  low: 0.5708
  high: 2.5708
  fixed: {x: -2.0, y: 0.7, phi: 1.5708, v: 0.0, x_g: 2.0, y_g: 0.7, table_a_x: -2.0, table_a_y: 1.5, table_b_x: 2.0, table_b_y: 1.5}
