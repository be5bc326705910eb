# The paper's optimizer: a genetic algorithm, one float gene per free parameter.
_target_: hri_pipeline.optimization.genetic.GeneticOptimizer
population_size: 32
max_generations: 80
patience: 25
