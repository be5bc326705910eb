# The paper's optimizer: a genetic algorithm, one float gene per free parameter
# (island model; INVALID individuals cost inf). Defaults tuned in benchmarks/bench_optimizers.py.
_target_: hri_pipeline.optimization.genetic.GeneticOptimizer
population_size: 120
max_generations: 120
n_islands: 4
patience: 15
