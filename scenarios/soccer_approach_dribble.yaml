# Approach the ball, then dribble it to a target (paper Fig. 1, Sec. IV-A, Table III soccer).
# The plan (approachball pos1 pos2) (dribbleball pos2 pos3) leaves the angle of approach and
# the speed at the ball free (Fig. 8). Greedy: each action optimised alone; refined: the
# current and the next action together.
name: soccer_approach_dribble
kind: refinement
stages: [plan, train, evaluate]
pddl:
  domain: pddl/soccer/domain.pddl
  problem: pddl/soccer/approach_dribble.pddl
  bindings: pddl/soccer/bindings.yaml
example_belief:                # the situation of Figs. 1 and 8
  robot.x: 0.0
  robot.y: 1.0
  robot.phi: 0.0
  robot.v: 0.0
  ball.x: 3.0
  ball.y: 1.0
  target.x: 1.0
  target.y: 3.0
  target.phi: 2.6
  target.v: 0.0
n_episodes: 100
belief_sampler:                # random robot, ball and dribble target per episode
  robot.x: {low: -4.0, high: 4.0}
  robot.y: {low: -2.5, high: 2.5}
  robot.phi: {low: -3.14159, high: 3.14159}
  robot.v: {value: 0.0}
  ball.x: {low: -3.0, high: 3.0}
  ball.y: {low: -2.0, high: 2.0}
  target.x: {low: -3.5, high: 3.5}
  target.y: {low: -2.2, high: 2.2}
  target.phi: {low: -3.14159, high: 3.14159}
  target.v: {value: 0.0}
optimizer_settings:            # per optimizer (by name): stop once the summed predicted duration
  genetic: {tol: 0.01}         # improves by < 10 ms over `patience` generations
baseline_mode: greedy
refined_mode: refined
models:                        # approach_ball is goto_pose towards the pose behind the ball
  approach_ball:
    action: goto_pose
    features: {goal_offset_m: 0.386}   # = robot.actions.approach_ball.features.goal_offset_m
failure_models:                # skill -> action whose failure model marks INVALID subgoals
  approach_ball: approach_ball
min_success_probability: 0.9   # approach only where the failure model is sure ...
laplace: true                  # ... counting a small pure leaf as less sure (s+1)/(n+2) ...
failure_margins:               # ... also with the start off by goto_pose's goal tolerance
  x: 0.1
  y: 0.1
  phi: 0.15
oracle:                        # brute-force execution of a grid over the free parameters
  n_episodes: 10
  points_per_parameter: 8
figures:
  n_trajectories: 3
  search_space_parameter: pos2.phi
paper: "Soccer (simulated): n=100, t_g 9.8 s, t_s 9.1 s, 6.6 %, p=0.00"
