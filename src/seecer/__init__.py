"""seecer: verify robot plans against a Discrete Event Calculus model of their world."""

__version__ = "0.1.0"
