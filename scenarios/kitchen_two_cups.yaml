# Kitchen scenario 2 (paper Sec. IV-A, Table III): the B21 brings two cups, one at a time.
# Plan: (goto_pose -> pick_up -> goto_pose -> put_down) x 2. Free: where the base stands at each
# table and its heading (pddl/kitchen/bindings.yaml). Greedy: each step optimised alone (its
# stand pose still accepted by every later arm step there); refined: the whole remaining chain
# (refined_mode: chain). Stand poses the arm skills' failure models reject are INVALID.
name: kitchen_two_cups
kind: refinement
stages: [plan, train, evaluate]
pddl:
  domain: pddl/kitchen/domain.pddl
  problem: pddl/kitchen/two_cups.pddl
  bindings: pddl/kitchen/bindings.yaml
apply_belief: true             # the world is laid out from each episode's belief
example_belief:
  robot.x: 0.0
  robot.y: -2.0
  robot.phi: 1.57
  robot.v: 0.0
  table_a.x: -2.0
  table_a.y: 1.5
  table_a.z: 0.625
  table_b.x: 2.0
  table_b.y: 1.5
  table_b.z: 0.625
  cup1.x: -2.1
  cup1.y: 1.4
  cup1.z: 0.625
  cup2.x: -1.8
  cup2.y: 1.45
  cup2.z: 0.625
  spot_b1.x: 1.9
  spot_b1.y: 1.4
  spot_b2.x: 2.2
  spot_b2.y: 1.45
n_episodes: 100
belief_sampler:                # same topology, randomly displaced (m, rad)
  robot.x: {low: -0.5, high: 0.5}
  robot.y: {low: -2.5, high: -1.5}
  robot.phi: {low: -3.14159, high: 3.14159}
  robot.v: {value: 0.0}
  table_a.x: {low: -2.5, high: -1.5}
  table_a.y: {low: 1.0, high: 2.0}
  table_a.z: {value: 0.625}    # the tables' top height (KitchenWorld.table_top_height_m)
  table_b.x: {low: 1.5, high: 2.5}
  table_b.y: {low: 1.0, high: 2.0}
  table_b.z: {value: 0.625}
  cup1.x: {plus: table_a.x, low: -0.3, high: -0.08}   # two cups: left and right half of the table
  cup1.y: {plus: table_a.y, low: -0.25, high: 0.1}
  cup1.z: {value: 0.625}
  cup2.x: {plus: table_a.x, low: 0.08, high: 0.3}
  cup2.y: {plus: table_a.y, low: -0.25, high: 0.1}
  cup2.z: {value: 0.625}
  spot_b1.x: {plus: table_b.x, low: -0.3, high: -0.08}
  spot_b1.y: {plus: table_b.y, low: -0.25, high: 0.1}
  spot_b2.x: {plus: table_b.x, low: 0.08, high: 0.3}
  spot_b2.y: {plus: table_b.y, low: -0.25, high: 0.1}
baseline_mode: greedy
refined_mode: chain           # subgoal refinement over the whole remaining chain (issue: "over the chain")
failure_models:                # each skill's own failure model: the arm's (unreachable, missed grasp,
  pick_up: pick_up             # ...) guard where the base may stand, the drive's (no path, touched a
  put_down: put_down           # table, timed out) which stand poses it reaches
  navigate: navigate
min_success_probability: 0.9   # stand only where the failure model is sure ...
failure_margins:               # ... also with the base off by goto_pose's goal tolerance (0.1 m,
  x: 0.17                      # 0.15 rad) in any direction plus ~1-2 cm of where the hand holds
  y: 0.17                      # the cup: a shift of 0.17 along x or y moves the base >= 0.12 m
  phi: 0.15                    # towards or away from any cup
optimizer_settings:            # per optimizer (by name): stop once the summed predicted duration
  genetic: {tol: 0.01}         # improves by < 10 ms over `patience` generations
figures:
  n_trajectories: 3
paper: "Kitchen (Sc. 2): n=100, t_g 91.7 s, t_s 85.4 s, 6.6 %, p=0.00"
