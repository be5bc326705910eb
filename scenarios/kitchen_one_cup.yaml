# Kitchen scenario 1 (paper Sec. IV-A, Table III): the B21 brings a cup from one table to another.
# Plan: navigate -> pick_up -> navigate -> put_down. Free: where the base stands at each
# table and its heading (pddl/kitchen/bindings.yaml). Greedy: each step optimised alone (its
# stand pose still accepted by every later arm step there); refined: the whole remaining chain.
# The drives go around the tables (navigate). Stand poses the arm skills' or the drive's
# failure models reject are INVALID; the rest pay for their risk.
name: kitchen_one_cup
kind: execution
robots: [b21]
stages: [plan, train, evaluate]
task:
  pddl:
    domain: pddl/kitchen/domain.pddl
    problem: pddl/kitchen/one_cup.pddl
    bindings: pddl/kitchen/bindings.yaml
  apply_belief: true           # the world is laid out from each episode's belief
  example_belief:
    robot: {x: 0.0, y: -2.0, phi: 1.57, v: 0.0}
    table_a: {x: -2.0, y: 1.5, z: 0.625}
    table_b: {x: 2.0, y: 1.5, z: 0.625}
    cup1: {x: -2.1, y: 1.4, z: 0.625}
    spot_b1: {x: 2.1, y: 1.4}
  belief_sampler:              # same topology, randomly displaced (m, rad)
    robot:
      x: {low: -0.5, high: 0.5}
      y: {low: -2.5, high: -1.5}
      phi: {low: -3.14159, high: 3.14159}
      v: {value: 0.0}
    table_a:
      x: {low: -2.5, high: -1.5}
      y: {low: 1.0, high: 2.0}
      z: {value: 0.625}        # the tables' top height (KitchenWorld.table_top_height_m)
    table_b:
      x: {low: 1.5, high: 2.5}
      y: {low: 1.0, high: 2.0}
      z: {value: 0.625}
    cup1:
      x: {plus: table_a.x, low: -0.3, high: 0.3}
      y: {plus: table_a.y, low: -0.25, high: 0.1}
      z: {value: 0.625}
    spot_b1:
      x: {plus: table_b.x, low: -0.3, high: 0.3}
      y: {plus: table_b.y, low: -0.25, high: 0.1}
episodes: 100
modes:
  greedy: {parameters: greedy, failures: priced}
  refined: {parameters: chain, failures: priced}   # subgoal refinement over the whole remaining chain
baseline: greedy
retry_penalty_s: 45.0          # a failed episode is run again: about one more episode (greedy: 32.5 s; the paper 46.5 s)
checks:                        # each arm skill's own failure model (unreachable, missed grasp, ...) guards
  pick_up: &arm_check          # where the base may stand:
    model: pick_up
    min_success_probability: 0.9   # stand only where the failure model is sure ...
    margins:                   # ... also with the base off by goto_pose's goal tolerance (0.1 m,
      x: 0.17                  # 0.15 rad) in any direction plus ~1-2 cm of where the hand holds
      y: 0.17                  # the cup: a shift of 0.17 along x or y moves the base >= 0.12 m
      phi: 0.15                # towards or away from any cup
    failure_cost_s: 30.0     # a missed grasp: about one more reach (risk priced in modes with failures: priced)
  put_down:
    <<: *arm_check
    model: put_down
  navigate:                    # the drive's own failure model (no path, touched a table, timed out)
    <<: *arm_check             # guards which stand poses it reaches, from a start off by the same
    model: navigate            # margins (a failed drive fails the delivery: priced like a missed grasp)
optimizer_settings:            # per optimizer (by name): stop once the summed predicted duration
  genetic: {tol: 0.01}         # improves by < 10 ms over `patience` generations
figures:
  trajectories: 3
paper: {label: "Kitchen (Sc. 1)", n: 100, t_g_s: 46.5, t_s_s: 41.5, improvement_pct: 10.0, p: 0.00}
