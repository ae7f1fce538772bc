"""EndMill Studio: interactive parametric design of solid carbide end mills (after Du, 2011)."""

__version__ = "0.1.0"
