"""Scenario handlers: ``scenario.kind`` in a scenario file selects one of these."""
