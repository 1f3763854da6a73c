"""Command line interface (``hypoid-exu``); see :func:`hypoid_exu.cli.main.main`."""
