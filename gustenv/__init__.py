"""gustenv: compressible unsteady thin-airfoil aerodynamics and gust load alleviation."""

__version__ = "0.1.0"
