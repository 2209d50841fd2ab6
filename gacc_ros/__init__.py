"""gacc_ros: evolving specialised robot teams for the GACC task (Nitschke, Schut, Eiben)."""

from gacc_ros import _numba_cache

__version__ = "0.1.0"

_numba_cache.configure()
