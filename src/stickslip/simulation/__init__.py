"""Simulating replicas of a particle, pooling their statistics, and the parameter grid of a run.

Explained in docs/guide/model.md.
"""
