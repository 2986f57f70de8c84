"""The figures of a run (docs/guide/reproducing.md)."""
