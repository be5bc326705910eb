# Approach the ball, then dribble it to a target (paper Fig. 1, Sec. IV-A, Table III soccer).
# The plan (approachball pos1 pos2) (dribbleball pos2 pos3) leaves the angle of approach and
# the speed at the ball free (Fig. 8). Both modes assert a subgoal before an approach that no
# choice lets pass; greedy optimises each action alone, refined the current and the next, and
# never runs a step whose priced failure risk exceeds greedy's choice of it by more than 0.5 s
# (1 point of collision probability at the guard's 50 s; development block: episodes 3000-3999
# of seeds 0 and 2, where refined collided in 5 and 5 episodes more than greedy without the
# bound, 1 and 2 with it, at 7.48 -> 6.89 % and 7.59 -> 7.10 % paired improvement).
name: soccer_approach_dribble
kind: execution
robots: [pioneer]
stages: [plan, train, evaluate]
task:
  pddl:
    domain: pddl/soccer/domain.pddl
    problem: pddl/soccer/approach_dribble.pddl
    bindings: pddl/soccer/bindings.yaml
  example_belief:              # the situation of Figs. 1 and 8
    robot: {x: 0.0, y: 1.0, phi: 0.0, v: 0.0}
    ball: {x: 3.0, y: 1.0}
    target: {x: 1.0, y: 3.0, phi: 2.6, v: 0.0}
  belief_sampler:              # random robot, ball and dribble target per episode
    robot:
      x: {low: -4.0, high: 4.0}
      y: {low: -2.5, high: 2.5}
      phi: {low: -3.14159, high: 3.14159}
      v: {value: 0.0}
    ball:
      x: {low: -3.0, high: 3.0}
      y: {low: -2.0, high: 2.0}
    target:
      x: {low: -3.5, high: 3.5}
      y: {low: -2.2, high: 2.2}
      phi: {low: -3.14159, high: 3.14159}
      v: {value: 0.0}
episodes: 100
modes:
  greedy: {parameters: greedy, assertion: approach, failures: priced}
  refined: {parameters: refined, assertion: approach, failures: priced, risk_over_greedy_s: 0.5}
baseline: greedy
retry_penalty_s: 25.0          # a failed episode is tried again: one more approach-and-dribble (greedy: 23 s on average)
models:                        # approach_ball is goto_pose towards the pose behind the ball
  approach_ball:
    action: goto_pose
    features: {goal_offset_m: 0.386}   # = robot.actions.approach_ball.features.goal_offset_m
  goto_pose_near_ball:
    action: goto_pose
checks:
  approach_ball:               # approach only where the guard (24000 approaches, extra trees) is sure,
    model: approach_ball_guard # and pay for the remaining risk: refinement must never buy speed with
    min_success_probability: 0.9   # failures, so a collision costs as much as 2.5 whole episodes
    failure_cost_s: 50.0       # (development seed 101: 0.2 expected collisions per 100 episodes; 30 s: 1.2)
  dribble_ball:
    model: dribble_ball
    min_success_probability: 0.9
    failure_cost_s: 30.0
  goto_pose_near_ball:
    model: goto_pose_near_ball
    min_success_probability: 0.9
    failure_cost_s: 30.0
assertions:
  approach:
    before: approach_ball
    subgoal:
      skill: goto_pose_near_ball
      goal_parameters: [x_g, y_g, phi_g, v_g]
      start_parameters: [x, y, phi, v]
      context: {ball_x: x_g, ball_y: y_g}
      aligned: {phi: phi_g}
      ranges: {x: [-4.5, 4.5], y: [-2.5, 2.5], v: [0.0, 0.05]}
      near: {x: [x_g, 2.0], y: [y_g, 2.0]}
    checks_from_subgoal:
      approach_ball: {model: approach_ball_from_subgoal, min_success_probability: 0.9, laplace: true, failure_cost_s: 30.0,
                      margins: {x: 0.1, y: 0.1, phi: 0.15}}   # from wherever the leg may end (goto_pose's tolerances)
    leg_subgoal:
      skill: goto_pose_near_ball
      goal_parameters: [x_g, y_g, phi_g, v_g]
      start_parameters: [x, y, phi, v]
      context: {ball_x: ball_x, ball_y: ball_y}
      ranges: {x: [-4.5, 4.5], y: [-2.5, 2.5], phi: [-3.14159, 3.14159], v: [0.0, 0.05]}
      near: {x: [ball_x, 2.0], y: [ball_y, 2.0]}
on_policy:                     # the guard also learns where the modes choose (pipeline/on_policy.py): in each
  model: approach_ball_guard   # of 2 rounds both modes run 1500 training episodes of their own; every approach
  skill: approach_ball         # they execute, as it ran and 4 times more with the heading moved by N(0, 0.2 rad)
  rounds: 2                    # and the speed by N(0, 0.05 m/s), joins the guard's 24000 random approaches,
  episodes: 1500               # and the guard is refitted (development block 3000-3999, seeds 0 and 2:
  repeats: 5                   # paired 7.35 -> 8.72 % and 7.46 -> 8.12 %; refined's collisions 4 -> 6 and
  perturbation: {phi_g: 0.2, v_g: 0.05}   # 2 -> 5, greedy's 4 -> 4 and 1 -> 1)
  wrap: [phi_g]
optimizer_settings:            # per optimizer (by name): stop once the summed predicted duration
  genetic: {tol: 0.01}         # improves by < 10 ms over `patience` generations
oracle:                        # brute force: 16 approach headings x 4 speeds at the ball, executed;
  episodes: 30                 # also the best of those refined's checks and risk bound admit (policy_*)
  points_per_parameter: {pos2.phi: 16, pos2.v: 4}
  like: refined
  confirm_streams: 0           # > 0: its choice, greedy and refined once more on this many other noise streams
figures:
  trajectories: 3
  search_space_parameter: pos2.phi
paper: {label: "Soccer (simulated)", n: 100, t_g_s: 9.8, t_s_s: 9.1, improvement_pct: 6.6, p: 0.00}
