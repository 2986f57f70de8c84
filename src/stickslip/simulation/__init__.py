"""Simulating replicas of a particle, pooling their statistics, and the parameter grid of a run."""
