"""Running the cases: :func:`run_cases` — the cache first, then the cases left, in this
process or on a pool, the results collected as they arrive."""

from __future__ import annotations

import time
import uuid
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from ...errors import ClusterError, HypoidExuError
from ...progress import Progress, estimate, report, span, stage
from .cache import CaseFiles
from .keys import Case
from .pool import CasePool, _call, _check_scheduler, _check_workers

if TYPE_CHECKING:
    from distributed import Client

__all__ = ["run_cases", "TICK_S", "RUNNING_CAP", "WORKER_START_S"]

def _named(case: Case, exc: BaseException) -> BaseException:
    """``exc`` with the case named: a HypoidExuError of the same class with the case in
    front of its message, any other exception with a note."""
    if isinstance(exc, HypoidExuError):
        try:
            new = type(exc)(f"{case.name}: {exc}")
        except TypeError:
            pass
        else:
            return new
    exc.add_note(f"in {case.name}")
    return exc


def _raise_named(case: Case, exc: Exception) -> NoReturn:
    new = _named(case, exc)
    if new is exc:
        raise exc
    raise new from exc


def _estimated(progress: Progress | None, part: Callable[[], Progress | None]
               ) -> Callable[[list[tuple[Case, float]]], None] | None:
    """A tick of :func:`_run_on`: the share of the next case to finish advances by the
    running cases' elapsed time over their estimates (each at most :data:`RUNNING_CAP`),
    so that a bar moves while the cases compute on the workers."""
    if progress is None:
        return None

    def tick(running: list[tuple[Case, float]]) -> None:
        now = time.monotonic()
        share = sum(min(RUNNING_CAP, (now - t0) / c.estimate_s) for c, t0 in running
                    if c.estimate_s)
        report(part(), min(RUNNING_CAP, share))

    return tick


def _run_here(cases: list[Case], finished: Callable[[Case, Any], None],
              part: Callable[[], Progress | None], progress: Progress | None = None) -> None:
    for case in cases:
        if len(cases) > 1:
            stage(progress, f"case {case.label or case.func.__name__}")
        try:
            result = case.compute(part())
        except Exception as exc:
            _raise_named(case, exc)
        finished(case, result)


#: interval of the progress estimate while cases run on a pool [s]
TICK_S = 1.0
#: a running case's estimated share is capped at this until its result arrives
RUNNING_CAP = 0.9

#: how long a run waits for the first worker of a pool or cluster before it says why [s]
WORKER_START_S = 60.0


def _wait_for_a_worker(client: Client) -> None:
    """Wait until the cluster has a worker; a pool whose workers never come up is an
    error that says the likely reasons, not a run that waits forever."""
    try:
        client.wait_for_workers(1, timeout=WORKER_START_S)
    except (TimeoutError, OSError) as exc:
        raise ClusterError(
            f"no worker process came up within {WORKER_START_S:g} s: a Python script that"
            " runs cases on a local pool must do so under `if __name__ == \"__main__\":`"
            " (each worker imports the script, and an unguarded script starts a pool"
            " again), or the machine is out of memory; a cluster given by its address has"
            " no workers (start one with `dask worker ADDRESS`)") from exc


def _run_on(client: Client, cases: list[Case], finished: Callable[[Case, Any], None],
            least_slots: int,
            tick: Callable[[list[tuple[Case, float]]], None] | None = None) -> None:
    """Hand the cases to the cluster in order, no more at a time than it has threads (at
    least ``least_slots``: the workers of a local pool that is still starting), and
    collect each result as it arrives; on a failure or Ctrl-C the cases handed out and
    not yet collected are cancelled.

    Handing out one case per free thread, rather than all at once, keeps a case from
    waiting behind a long one on a busy worker while another worker is idle.
    """
    from distributed import KilledWorker, as_completed

    tag = uuid.uuid4().hex[:8]
    queue = list(cases)
    waiting: dict[Any, Case] = {}
    arrived = as_completed(loop=client.loop)

    def hand_out() -> None:
        slots = max(least_slots, sum(client.nthreads().values()))
        while queue and len(waiting) < slots:
            case = queue.pop(0)
            future = client.submit(_call, case.func, case.inputs, pure=False,
                                   key=f"{case.func.__name__}-{case.key}-{tag}")
            waiting[future] = case
            started[future] = time.monotonic()
            arrived.add(future)

    started: dict[Any, float] = {}

    def next_arrived() -> Any:
        while tick is not None and not arrived.has_ready():
            tick([(waiting[f], started[f]) for f in waiting])
            if arrived.is_empty():
                break
            time.sleep(TICK_S)
        return next(arrived)

    if not client.nthreads():
        _wait_for_a_worker(client)
    try:
        hand_out()
        while not arrived.is_empty():
            future = next_arrived()
            case = waiting.pop(future)
            started.pop(future, None)
            try:
                result = future.result()
            except KilledWorker as exc:
                raise ClusterError(f"{case.name}: the worker processes computing it died"
                                   " again and again (out of memory, or a crash in compiled"
                                   " code?); the finished cases are kept") from exc
            except Exception as exc:
                _raise_named(case, exc)
            finished(case, result)
            future.release()
            hand_out()
    finally:
        if waiting:
            client.cancel(list(waiting))


def run_cases(cases: Iterable[Case], *, cache_dir: str | Path | None = None,
              scheduler: str | CasePool | None = None, workers: int | None = None,
              progress: Progress | None = None) -> list[Any]:
    """Run independent cases; the results in the order of ``cases``.

    Cases with the same key are computed once.  Results are collected as they finish;
    with ``cache_dir`` each is stored at once and the cases found there are not
    computed.  A failing case stops the run (the cases not yet finished are cancelled;
    those finished stay in the cache) and its error is raised with the case named.

    Parameters
    ----------
    cases : iterable of Case
        The cases.
    cache_dir : str or Path, optional
        Folder of the case cache (created if need be); None: no cache.
    scheduler : str, CasePool or None
        None: a local pool of ``workers`` processes, started for this call where it pays
        (:class:`CasePool`) and closed at its end; ``"serial"``: this process;
        ``"tcp://HOST:PORT"``: a running dask.distributed cluster; a :class:`CasePool`:
        that pool, left open.
    workers : int, optional
        Processes of the local pool, at most one per case to compute (default:
        :func:`default_workers`, started only where it pays); 1 computes in this
        process.
    progress : callable, optional
        Called with the share of the cases done, cached ones included
        (:mod:`hypoid_exu.progress`).

    Returns
    -------
    list
        ``case.func(**case.inputs)`` of each case.

    Raises
    ------
    HypoidExuError
        Of the class a case raised, its message prefixed with the case.
    ClusterError
        A bad ``workers`` or ``scheduler``, a scheduler that does not answer, or a case
        whose worker processes kept dying.
    OutputError
        The cache folder cannot be written.
    KeyboardInterrupt
        Ctrl-C: the pool is closed (the finished cases stay in the cache) and the
        interrupt goes on.

    Examples
    --------
    >>> from hypoid_exu.studies.runner import Case, run_cases
    >>> from math import hypot
    >>> run_cases([Case(hypot, {"x": 3.0, "y": 4.0})], scheduler="serial")
    [5.0]
    """
    todo = list(cases)
    for c in todo:
        if not isinstance(c, Case):
            raise TypeError(f"run_cases: {c!r} is not a Case")
    if isinstance(scheduler, CasePool):
        if workers is not None:
            raise ClusterError(f"workers={workers} with a CasePool: the pool has its workers")
    else:
        _check_workers(workers)
        _check_scheduler(scheduler, workers)
    unique: dict[str, Case] = {}
    for c in todo:
        unique.setdefault(c.key, c)  # the first case of each key
    files = CaseFiles(cache_dir) if cache_dir is not None else None
    results: dict[str, Any] = {}
    if files is not None:
        for key in unique:
            found, result = files.load(key)
            if found:
                results[key] = result
    total = len(unique)
    report(progress, len(results) / total if total else 1.0)

    def finished(case: Case, result: Any) -> None:
        if files is not None:
            files.store(case, result)
        results[case.key] = result
        report(progress, len(results) / total)

    def part() -> Progress | None:  # the share of the next case to finish
        return span(progress, len(results) / total, (len(results) + 1) / total)

    pending = [c for k, c in unique.items() if k not in results]
    if pending:
        if isinstance(scheduler, CasePool):
            _run_pending(scheduler, pending, finished, part, progress)
        else:
            with CasePool(scheduler, workers=workers) as pool:
                _run_pending(pool, pending, finished, part, progress)
    return [results[c.key] for c in todo]


def _run_pending(pool: CasePool, pending: list[Case], finished: Callable[[Case, Any], None],
                 part: Callable[[], Progress | None], progress: Progress | None) -> None:
    """The cases not in the cache, here or on the pool; ``progress`` is told what runs
    (:func:`~hypoid_exu.progress.stage`): the pool starting, the cases done."""
    if not pool.in_process and pool._client is None and (pool.scheduler is not None
                                                         or pool._pays(pending)):
        stage(progress, "connecting to the cluster" if pool.scheduler is not None
              else "starting the worker processes")
    client = pool.client(pending)
    work = sum(c.estimate_s or 0.0 for c in pending)  # the cases' estimates [s]
    if client is None:
        estimate(progress, work)
        _run_here(pending, finished, part, progress)
    else:
        estimate(progress, work / max(pool.least_slots, 1))
        n = len(pending)
        stage(progress, f"{n} case{'s' if n > 1 else ''} on the worker processes")

        def done(case: Case, result: Any) -> None:
            finished(case, result)
            stage(progress, f"case {case.label or case.func.__name__} done")

        _run_on(client, pending, done, pool.least_slots, tick=_estimated(progress, part))
