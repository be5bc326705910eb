# letters refined for time and energy (beyond the paper): the duration-only refinement of the
# waypoint velocities (refined, the baseline) against one that also prices the joint motors'
# work (refined_energy: predicted duration + objective.energy_j seconds per joule).
# Trade-off: python -m hri_pipeline --multirun robot=powercube scenario=letters_energy 'scenario.objective.energy_j=0,0.5,1,2,5'
defaults:
  - letters
  - _self_

name: letters_energy
modes:
  baseline: {objective: {duration_s: 1.0}}
  refined: {objective: {duration_s: 1.0}}
  refined_energy: {parameters: refined}
baseline: refined
objective: {duration_s: 1.0, energy_j: 2.0}   # a letter costs about 0.5 J and 4 s: 2 s per joule weighs its energy like a quarter of its time
oracle: {episodes: 0}
