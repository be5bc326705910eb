# Drawing letters with the PowerCube arm (paper Sec. IV-A, Fig. 12, Table III "Manipulation").
# No planner: each letter is a chain of reach actions through 4-5 joint-space waypoints.
# Baseline: zero joint velocity at every waypoint. Refined: the waypoint velocities are
# chosen by subgoal refinement with the learned reach model (current and next action).
name: letters
kind: execution
robots: [powercube]
stages: [train, evaluate]
task:
  letters:
    velocity_limits: [0.9, 1.2]    # free waypoint velocities within +-qdot_max of each joint (rad/s)
    space:                         # where the unit-square letters are drawn
      kind: pen                    # pen: drawn on the table through inverse kinematics; joint: a box in joint space
      box: {q1: [-0.8, 0.8], q2: [-0.7, 0.7]}      # kind=joint: joint ranges of the letter square (rad)
      link_lengths_m: [0.35, 0.30]                 # kind=pen: the arm's links
      origin_m: [0.32, -0.12]                      # kind=pen: lower-left corner of the square (m)
      size_m: 0.24                                 # kind=pen: side of the square (m)
      elbow: up                                    # kind=pen: inverse-kinematics branch
    strokes:                       # in the unit square; inverse kinematics gives the joint waypoints
      A: [[0.0, 0.0], [0.5, 1.0], [1.0, 0.0], [0.75, 0.5], [0.25, 0.5]]
      B: [[0.0, 0.0], [0.0, 1.0], [0.9, 0.75], [0.1, 0.5], [0.9, 0.2]]
      C: [[1.0, 0.9], [0.2, 1.0], [0.0, 0.1], [1.0, 0.0]]
      D: [[0.0, 0.0], [0.0, 1.0], [1.0, 0.5], [0.1, 0.05]]
      E: [[1.0, 1.0], [0.0, 1.0], [0.0, 0.5], [0.1, 0.0], [1.0, 0.0]]
      F: [[1.0, 1.0], [0.0, 1.0], [0.0, 0.5], [0.7, 0.5], [0.1, 0.0]]
      G: [[1.0, 1.0], [0.0, 0.9], [0.1, 0.0], [1.0, 0.1], [0.6, 0.5]]
      H: [[0.0, 1.0], [0.0, 0.0], [0.1, 0.5], [1.0, 0.5], [1.0, 0.0]]
      I: [[0.2, 1.0], [0.8, 1.0], [0.5, 0.6], [0.5, 0.0]]
      J: [[0.3, 1.0], [1.0, 1.0], [0.9, 0.1], [0.0, 0.2]]
      K: [[0.0, 1.0], [0.0, 0.0], [1.0, 1.0], [0.2, 0.5], [1.0, 0.0]]
      L: [[0.0, 1.0], [0.0, 0.6], [0.0, 0.0], [1.0, 0.0]]
      M: [[0.0, 0.0], [0.0, 1.0], [0.5, 0.4], [1.0, 1.0], [1.0, 0.0]]
      N: [[0.0, 0.0], [0.0, 1.0], [1.0, 0.0], [1.0, 1.0]]
      O: [[0.5, 1.0], [0.0, 0.5], [0.5, 0.0], [1.0, 0.5], [0.6, 1.0]]
      P: [[0.0, 0.0], [0.0, 1.0], [1.0, 0.8], [0.9, 0.5], [0.1, 0.45]]
      Q: [[0.5, 1.0], [0.0, 0.5], [0.5, 0.0], [1.0, 0.6], [0.6, 0.4]]
      R: [[0.0, 0.0], [0.0, 1.0], [1.0, 0.75], [0.1, 0.5], [1.0, 0.0]]
      S: [[1.0, 1.0], [0.0, 0.8], [1.0, 0.3], [0.0, 0.0]]
      T: [[0.0, 1.0], [1.0, 1.0], [0.5, 0.95], [0.5, 0.0]]
      U: [[0.0, 1.0], [0.0, 0.1], [0.9, 0.0], [1.0, 1.0]]
      V: [[0.0, 1.0], [0.25, 0.5], [0.5, 0.0], [1.0, 1.0]]
      W: [[0.0, 1.0], [0.25, 0.0], [0.5, 0.6], [0.75, 0.0], [1.0, 1.0]]
      X: [[0.0, 1.0], [1.0, 0.0], [0.5, 0.0], [0.0, 0.0], [1.0, 1.0]]
      Y: [[0.0, 1.0], [0.5, 0.5], [1.0, 1.0], [0.5, 0.45], [0.5, 0.0]]
      Z: [[0.0, 1.0], [1.0, 1.0], [0.0, 0.0], [1.0, 0.0]]
modes:
  baseline: {parameters: fixed, value: 0.0}   # zero joint velocity at the waypoints
  refined: {parameters: refined}
baseline: baseline
retry_penalty_s: 5.0           # a letter not finished: draw it again (about one more letter)
oracle:                        # brute-force execution of a grid over each letter's free velocities
  episodes: 26
  points_per_parameter: 5
  like: refined
figures:
  trajectories: 12
paper: {label: "Manipulation", n: 4, t_g_s: 10.6, t_s_s: 10.0, improvement_pct: 5.7, p: 0.08}
