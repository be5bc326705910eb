"""hri_pipeline: learning predictive knowledge to optimise robot motor control.

Declarative knowledge (PDDL plans), procedural knowledge (skills in pybullet) and predictive
knowledge (action models learned from observed executions), composed by Hydra configs.
"""

__version__ = "0.1.0"
