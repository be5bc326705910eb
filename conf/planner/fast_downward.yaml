name: fast-downward
