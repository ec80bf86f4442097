"""sitetwin: optimal robot-fleet planning, replanning and a live digital twin for construction."""

__version__ = "0.1.0"

__all__ = ["__version__"]
