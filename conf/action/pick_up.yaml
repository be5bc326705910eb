# pick_up: reach for the cup from the base pose (x, y, phi), grasp it, lift it to the carry pose.
defaults:
  - /features@features: base_frame
  - _self_

name: pick_up
failure_model: true     # also learn when it fails (unreachable, grasp missed, ...)
skill:
  _target_: hri_pipeline.skills.manipulation.PickUp
  regrasps: 1           # a missed grasp backs up, looks at the cup again and tries once more
n_train: 750
sampler:                # the first table is placed under the target by reset_to (see the skill)
  x: {low: -0.8, high: 0.8}          # base along the table's -y side, as `near` in pddl/kitchen/bindings.yaml
  y: {low: -1.1, high: -0.6}
  phi: {low: 0.5708, high: 2.5708}   # pi/2 +- 1.0: turned towards the table
  obj_x: {low: -0.3, high: 0.3}      # the cup (or spot) on the table top
  obj_y: {low: -0.25, high: 0.1}
  obj_z: {value: 0.625}              # table top height of the kitchen's tables
