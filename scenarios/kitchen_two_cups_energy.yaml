# kitchen_two_cups refined for time and energy (beyond the paper): the duration-only chain
# refinement (refined, the baseline) against one that minimises the predicted duration plus
# objective.energy_j seconds per joule the drives spend (refined_energy; energy models learned
# like the duration models, pipeline/energy_models.py). Both on the same episodes; the
# comparison reports the time change and the energy saving, paired.
# Trade-off: python -m hri_pipeline --multirun robot=b21 scenario=kitchen_two_cups_energy 'scenario.objective.energy_j=0,0.02,0.1,0.2,0.5'
defaults:
  - kitchen_two_cups
  - _self_

name: kitchen_two_cups_energy
modes:
  greedy: {objective: {duration_s: 1.0}}
  refined: {objective: {duration_s: 1.0}}
  refined_energy: {parameters: chain, failures: priced}   # the scenario's objective
baseline: refined
# A delivery costs about 60 s and 940 J. 0.5 s per joule was chosen on the development seed 100
# (30 episodes, weights 0.02-0.5): the largest energy saving, 3.0 % for +0.4 % time, all episodes
# delivered; 0.05 saved 2.2 % and missed one grasp. The saving levels off near 3 %.
objective: {duration_s: 1.0, energy_j: 0.5}
