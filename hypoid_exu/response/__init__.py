"""The recorded response of a time-domain run, as data (no exudyn, no solver).

The Exudyn model (:mod:`hypoid_exu.mbs`) writes a :class:`TimeResponse`; post-processing,
the studies, the plots and the report read it, without importing exudyn.
"""

from .time_response import TimeResponse

__all__ = ["TimeResponse"]
