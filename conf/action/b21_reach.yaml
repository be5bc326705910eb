# reach: the arm motion alone to the pre-grasp pose of a target (Table I "B21 reach"); an
# out-of-reach target is a failure (unreachable), learned by a reachability model.
defaults:
  - /features@features: base_frame
  - _self_

name: reach
failure_model: true     # reachability: predicted before a stand pose is chosen
skill:
  _target_: hri_pipeline.skills.manipulation.Reach
n_train: 2200           # paper Table I (B21 reach): 2200 episodes
sampler:                # the first table is placed under the target by reset_to (see the skill)
  x: {low: -0.8, high: 0.8}          # base along the table's -y side, as `near` in pddl/kitchen/bindings.yaml
  y: {low: -1.1, high: -0.6}
  phi: {low: 0.5708, high: 2.5708}   # pi/2 +- 1.0: turned towards the table
  obj_x: {low: -0.3, high: 0.3}      # the cup (or spot) on the table top
  obj_y: {low: -0.25, high: 0.1}
  obj_z: {value: 0.625}              # table top height of the kitchen's tables
plot:
  regions:              # where the base may stand (facing +y) to reach a cup at the origin
    vary: [x, y]
    low: [-1.2, -1.4]
    high: [1.2, 0.4]
    fixed: {obj_x: 0.0, obj_y: 0.0, obj_z: 0.625}
    panels: {phi: [1.5708, 0.9708, 2.1708]}
    markers: [[0.0, 0.0, "o"]]
