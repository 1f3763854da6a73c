"""Reports: the paper's reference values and the ``reproduce`` report."""
