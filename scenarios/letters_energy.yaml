# letters refined for time and energy (beyond the paper): the duration-only refinement of the
# waypoint velocities (refined, the baseline) against one that also prices the joint motors'
# work (refined_energy: predicted duration + objective.energy_j seconds per joule).
# Trade-off: python -m hri_pipeline --multirun robot=powercube scenario=letters_energy 'scenario.objective.energy_j=0,0.5,1,2,5,10,20,50,100'
defaults:
  - letters
  - _self_

name: letters_energy
modes:
  baseline: {objective: {duration_s: 1.0}}
  refined: {objective: {duration_s: 1.0}}
  refined_energy: {parameters: refined}
baseline: refined
# A letter costs about 0.5 J and 4 s. 20 s per joule was chosen on the development seeds 100 and
# 101 (weights 0.5-1000): 3.2 % / 6.8 % less energy for +1.8 % / -0.9 % time; 2 s per joule saved
# 1.7 % / 3.9 %; 50 saved 3.6 % / 6.8 % but cost 2.7 % time on seed 100, close to a 3 % bound.
objective: {duration_s: 1.0, energy_j: 20.0}
oracle: {episodes: 0}
