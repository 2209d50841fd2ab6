"""gacc_ros: evolving specialised robot teams for the GACC task (Nitschke, Schut, Eiben)."""

__version__ = "0.1.0"
