# Random ball approaches with and without subgoal assertion (paper Sec. V, Fig. 11, Table II).
# goto_pose knows nothing of the ball; a decision tree learned from 1000 approaches predicts
# when it bumps into the ball; then a goto_pose to a refined subgoal is inserted first.
name: soccer_ball_approach
kind: execution
robots: [pioneer]
stages: [train, evaluate]
task:
  action: approach_ball        # robot.actions.approach_ball: its sampler draws the random approaches
episodes: 100
first_episode: 0               # episodes first_episode ... + episodes - 1 (e.g. 1000: a validation block)
modes:
  without_assertion: {parameters: fixed}                   # the plain approach, nothing to choose
  with_assertion: {parameters: refined, assertion: approach}
baseline: without_assertion
retry_penalty_s: 10.0          # a touched ball: roll back and approach again (about one more approach)
models:                        # duration predictors for refining the subgoal
  approach_ball:
    action: goto_pose
    features: {goal_offset_m: 0.386}   # = robot.actions.approach_ball.features.goal_offset_m
  goto_pose_near_ball:
    action: goto_pose
checks:
  approach_ball:               # whether to assert, and the approach from the subgoal: the Table II tree ...
    model: approach_ball
    min_success_probability: 0.9   # ... only where it is sure ...
    laplace: true              # ... counting a small pure leaf as less sure: (s+1)/(n+2) ...
    margins: {x: 0.2, y: 0.2, phi: 0.4}   # ... also with the subgoal missed by twice goto_pose's tolerance
    failure_cost_s: 30.0       # a touched ball costs about 4 approaches: refinement adds (1 - p) x 30 s, so it
                               # takes a safer subgoal over a slightly faster, less sure one
  goto_pose_near_ball:         # subgoals whose leg is predicted to touch the ball are INVALID
    model: goto_pose_near_ball
    min_success_probability: 0.9   # the leg's random forest must be that sure (held out: 99.8 % of the legs it
    failure_cost_s: 30.0       # accepts at 0.9 succeed, so no ball margins); its averaged leaf shares need no Laplace
assertions:
  approach:
    before: approach_ball
    subgoal:
      skill: goto_pose_near_ball   # reaches the asserted subgoal (goto_pose, with the ball lying there)
      goal_parameters: [x_g, y_g, phi_g, v_g]
      start_parameters: [x, y, phi, v]
      context: {ball_x: x_g, ball_y: y_g}   # the ball it must not push: the approach's ball
      aligned: {phi: phi_g}        # the subgoal faces the way the approach must arrive: no U-turn next to the ball
      ranges:                      # where the subgoal may lie (field, m; m/s)
        x: [-4.5, 4.5]
        y: [-2.5, 2.5]
        v: [0.0, 0.05]             # (nearly) stop there: a moving start carries its turn rate, which the model cannot see
      near: {x: [x_g, 2.0], y: [y_g, 2.0]}   # ... and within 2 m of the ball: the leg model learned goals there
    checks_from_subgoal:           # the approach from a subgoal must also pass a model learned from approaches at
      approach_ball:               # such starts (at rest, facing phi_g, within 2 m of the ball)
        model: approach_ball_from_subgoal
        min_success_probability: 0.9
        laplace: true
        margins: {x: 0.1, y: 0.1, phi: 0.15}   # from wherever the leg may end: goto_pose's tolerances (m, rad)
        failure_cost_s: 30.0
    leg_subgoal:                   # no subgoal lets the leg pass (a start next to the ball: every leg towards a good
      skill: goto_pose_near_ball   # subgoal touches it): one more subgoal before the leg, which may face any way
      goal_parameters: [x_g, y_g, phi_g, v_g]
      start_parameters: [x, y, phi, v]
      context: {ball_x: ball_x, ball_y: ball_y}   # the same ball, as the leg sees it
      ranges:
        x: [-4.5, 4.5]
        y: [-2.5, 2.5]
        phi: [-3.14159, 3.14159]
        v: [0.0, 0.05]
      near: {x: [ball_x, 2.0], y: [ball_y, 2.0]}
    leg_subgoals: 1
figures:
  trajectories: 4
paper: {table_II_accuracy_pct: 89, success_without_pct: 47, success_with_pct: 97, predicted_fail_pct: 52}
