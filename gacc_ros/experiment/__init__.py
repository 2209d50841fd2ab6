"""Experiment orchestration: the grid of evolution runs, their test phases and lesion
studies (sections 4.5, 5, 6.2), above evolution and analysis (docs/experiments.md)."""
