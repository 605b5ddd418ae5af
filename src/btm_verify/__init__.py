"""btm-verify: design-time verification of Behavior Trees with contingency monitors."""

__version__ = "0.1.0"
