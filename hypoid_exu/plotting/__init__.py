"""Figures (matplotlib, Agg backend, imported lazily inside each function's module)."""
