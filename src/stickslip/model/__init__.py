"""The model: the particle's dynamics, the wall laws and their constants (docs/guide/model.md)."""
