"""Independent cases of a study, run in parallel and kept one file per case.

A study is a set of independent computations, each a module-level function called with
keyword inputs: a :class:`Case`.  :func:`run_cases` runs them

* in this process (``scheduler="serial"`` or ``workers=1``),
* on a pool of local worker processes started for the call and closed after it (the
  default, where the cases' estimated work pays for the pool's start; a dask.distributed
  ``LocalCluster``, one thread per process), or
* on a running dask.distributed cluster (``scheduler="tcp://HOST:PORT"``),

and returns the results in the order of the cases.  A :class:`CasePool` keeps one pool
for several calls.

With a case cache (``cache_dir``) each result is stored, as soon as it arrives in this
process, in a file named by the case's key (:attr:`Case.key`, a hash of the function,
its inputs and the result-format version); a case whose file exists is not computed
again.  A file is written under a temporary name and renamed, so a killed run leaves
whole files only; a file that does not read back whole is computed anew.  A worker
process killed during a run loses the case it was computing, nothing else: the pool
starts a new worker and computes the case again.  docs/running.md tells the whole story.

Neither exudyn nor matplotlib is imported here: a case's function imports what it needs.

The package has one module per job: :mod:`.keys` (a case and its key), :mod:`.pool`
(where cases run: this process, a local pool, a cluster), :mod:`.cache` (the case files)
and :mod:`.execution` (:func:`run_cases`).
"""

from .execution import run_cases
from .keys import KEY_LENGTH, Case, canonical_inputs, case_key
from .pool import POOL_PAYS_S, CasePool, default_workers

__all__ = ["Case", "CasePool", "run_cases", "case_key", "canonical_inputs", "default_workers",
           "KEY_LENGTH", "POOL_PAYS_S"]
