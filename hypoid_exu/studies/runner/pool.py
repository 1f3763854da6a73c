"""Where the cases run: this process, a pool of local worker processes (a
dask.distributed ``LocalCluster``) or a running dask.distributed cluster."""

from __future__ import annotations

import logging
import multiprocessing
import os
import signal
import threading
from collections.abc import Callable, Mapping
from types import TracebackType
from typing import TYPE_CHECKING, Any

from ...errors import ClusterError
from .keys import Case

if TYPE_CHECKING:
    from distributed import Client, LocalCluster

__all__ = ["CasePool", "default_workers", "dask_setup", "POOL_PAYS_S"]

#: seconds to wait for a dask scheduler to answer
_CONNECT_TIMEOUT_S = 10
#: least estimated work [s] for which a default local pool starts: a few times what the
#: pool costs to start (1.1-1.9 s measured for two workers on 2 cores, most of it the
#: fork server importing numpy, scipy and the package; closing takes 0.05 s)
POOL_PAYS_S = 5.0


def _call(func: Callable[..., Any], inputs: Mapping[str, Any]) -> Any:
    """What a worker runs (the inputs are not the keywords of ``Client.submit``)."""
    return func(**inputs)


def dask_setup(worker: Any) -> None:
    """Set-up of each worker process of a local pool (a dask preload, run as it starts).

    Ctrl-C at a terminal reaches every process of the foreground group: the pool's own
    process takes it (it closes the pool and the run ends with one line), its workers
    ignore it rather than each print a traceback.  Workers forked from the fork server
    of :func:`_start_forkserver` ignore it from their start; this covers the others (no
    fork server on the platform, or one started before the pool).
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def default_workers() -> int:
    """Worker processes of the local pool by default: the cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _check_workers(workers: Any) -> None:
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or workers < 1):
        raise ClusterError(f"workers={workers!r}: expected a whole number >= 1 of worker"
                           " processes")


def _check_scheduler(scheduler: Any, workers: int | None) -> None:
    if scheduler is None or scheduler == "serial":
        return
    if not isinstance(scheduler, str) or not scheduler.strip() or any(
            c.isspace() for c in scheduler):
        raise ClusterError(f"scheduler={scheduler!r}: expected the address of a running dask"
                           " scheduler (like tcp://HOST:8786) or 'serial'")
    if workers is not None:
        raise ClusterError(f"workers={workers} with scheduler={scheduler}: the cluster's"
                           " own workers run the cases, give one of the two")


class CasePool:
    """Where cases run, kept for several :func:`run_cases` calls; a context manager.

    A local pool starts on first need, with at most one worker per case of the call that
    starts it, and only if it pays: when ``workers`` is not given, a call whose cases
    carry estimates (:attr:`Case.estimate_s`) that add up to less than
    :data:`POOL_PAYS_S` computes in this process, as does a call with a single case to
    compute.

    Parameters
    ----------
    scheduler : str or None
        None: a pool of local worker processes (a dask.distributed ``LocalCluster``, one
        thread each), closed with the pool; ``"serial"``: this process, no dask; an
        address ``"tcp://HOST:PORT"``: the running dask.distributed cluster there
        (``dask scheduler`` prints it).
    workers : int, optional
        Worker processes of the local pool (default :func:`default_workers`, started
        only where it pays); 1 computes in this process.  Not with an address.

    Raises
    ------
    ClusterError
        A bad ``workers`` or ``scheduler`` value.
    """

    def __init__(self, scheduler: str | None = None, *, workers: int | None = None) -> None:
        _check_workers(workers)
        _check_scheduler(scheduler, workers)
        self.scheduler = scheduler
        self.workers = workers
        self._client: Client | None = None
        self._cluster: LocalCluster | None = None
        self._config: Any = None  # the dask configuration of the local pool, while it runs
        #: cases handed to the cluster at a time at least (the local pool's workers)
        self.least_slots = 1

    @property
    def in_process(self) -> bool:
        """Whether every case is computed in this process."""
        return self.scheduler == "serial" or (self.scheduler is None and self.workers == 1)

    def _pays(self, cases: list[Case]) -> bool:
        """Whether a local pool not yet running should start for ``cases``."""
        if len(cases) <= 1:
            return False
        estimates = [c.estimate_s for c in cases]
        if self.workers is not None or any(e is None for e in estimates):
            return True
        return sum(e for e in estimates if e is not None) >= POOL_PAYS_S

    def client(self, cases: list[Case]) -> Client | None:
        """The dask client for ``cases`` (the pool is started now if need be), or None to
        compute them in this process."""
        if self.in_process or (self._client is None and self.scheduler is None
                               and not self._pays(cases)):
            return None
        self.start(len(cases))
        return self._client

    def start(self, n_cases: int | None = None) -> None:
        """Start the pool now: its worker processes come up in the background while this
        process goes on, and cases submitted meanwhile wait for them.  Nothing is done if
        the pool runs already or the cases run in this process.

        Parameters
        ----------
        n_cases : int, optional
            Cases the local pool is started for: it gets no more workers than that.
        """
        if self.in_process or self._client is not None:
            return
        if self.scheduler is not None:
            self._client = _connect(self.scheduler)
            return
        import dask
        from distributed import Client, LocalCluster

        n_workers = self.workers or default_workers()
        if n_cases is not None:
            n_workers = max(1, min(n_workers, n_cases))
        self.least_slots = n_workers
        if "forkserver" in multiprocessing.get_all_start_methods():
            self._config = dask.config.set(
                {"distributed.worker.multiprocessing-method": "forkserver"})
            _start_forkserver()
        # the workers' logs (a failed case, a worker restarted after a crash, the
        # shutdown) would break the command line's one-line messages: every failure is
        # raised here instead; the pool's HTTP server takes any free local port (its
        # default, 8787, may belong to another pool and bring a warning)
        cluster = LocalCluster(n_workers=0, threads_per_worker=1, processes=True,
                               dashboard_address="127.0.0.1:0",
                               silence_logs=logging.CRITICAL, preload=[__name__])
        self._cluster = cluster
        self._client = Client(cluster.scheduler_address, set_as_default=False)
        cluster.scale(n_workers)  # returns at once

    def close(self) -> None:
        """Close the client and the local pool (a running cluster stays up)."""
        client, cluster, config = self._client, self._cluster, self._config
        self._client = self._cluster = self._config = None
        try:
            if client is not None:
                client.close()
        finally:
            try:
                if cluster is not None:
                    cluster.close()
            finally:
                if config is not None:
                    config.__exit__(None, None, None)

    def __enter__(self) -> CasePool:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()


def _start_forkserver() -> None:
    """Start multiprocessing's fork server, from which the local pool forks its workers.

    It starts with Ctrl-C ignored, and so do the workers it forks (the workers restarted
    after a crash too): Ctrl-C at a terminal reaches every process of the foreground
    group, and only this process should take it (it closes the pool; the run ends with
    one line).  It imports dask.distributed, numpy, scipy and this package once, with
    the environment a dask worker gets (one BLAS thread), so that a worker is up in a
    fraction of a second.  Nothing changes if it runs already.
    """
    import multiprocessing.forkserver

    import dask
    from distributed.utils import get_mp_context

    get_mp_context().set_forkserver_preload(["distributed", __name__])
    env = dask.config.get("distributed.nanny.pre-spawn-environ")
    os.environ.update({k: str(v) for k, v in env.items()})  # as a dask nanny does
    if threading.current_thread() is not threading.main_thread():
        multiprocessing.forkserver.ensure_running()
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)  # inherited by the server
    try:
        multiprocessing.forkserver.ensure_running()
    finally:
        signal.signal(signal.SIGINT, previous)


def _connect(address: str) -> Client:
    from distributed import Client

    try:
        return Client(address, timeout=_CONNECT_TIMEOUT_S, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ClusterError(f"scheduler={address}: no dask scheduler answered within"
                           f" {_CONNECT_TIMEOUT_S} s ({exc}); expected the address that"
                           " `dask scheduler` prints, like tcp://HOST:8786") from None
