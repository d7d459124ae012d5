"""The cluster's address and the job a search sends to it (see `seecer.verify.cluster`)."""

from __future__ import annotations

import hashlib
import logging
import os
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from seecer.dec.loader import FOUNDATIONS_DIR
from seecer.errors import SeecerError

DEFAULT_SPLIT_AFTER = 1.0  # seconds a task runs before it hands its siblings back
DEFAULT_CONNECT_TIMEOUT = 10.0
_POLL_EVERY = 0.2  # seconds between a task's looks at the stop point

_MAX_RERUNS = 64  # subtrees searched again (see _first_mismatch); then the client finishes
_ALL = "all"  # the stop point that ends every task (an error, an interruption)


# ---------------------------------------------------------------- the address


@dataclass(frozen=True)
class ClusterSpec:
    """Where to run: a scheduler's address, or a local cluster of `workers` processes."""

    address: str | None = None
    workers: int | None = None

    def __str__(self) -> str:
        return self.address if self.address is not None else f"local:{self.workers}"


def parse_spec(text: str) -> ClusterSpec:
    """`tcp://HOST:PORT` (also `tls://`) or `local:N`; anything else is bad input."""
    if text.startswith("local:"):
        n = text[len("local:") :]
        if not n.isdigit() or int(n) < 1:
            raise SeecerError(f"--cluster {text}: write local:N with N >= 1 worker processes")
        return ClusterSpec(workers=int(n))
    scheme, sep, rest = text.partition("://")
    host, colon, port = rest.rpartition(":")
    if scheme in ("tcp", "tls") and sep and colon and host and port.isdigit():
        return ClusterSpec(address=text)
    raise SeecerError(
        f"--cluster {text}: give a Dask scheduler as tcp://HOST:PORT, or local:N "
        "for N local worker processes"
    )


def _distributed():
    try:
        import distributed
    except ImportError:
        raise SeecerError(
            "--cluster needs Dask distributed: pip install 'seecer[cluster]'"
        ) from None
    return distributed


@contextmanager
def connect(spec: ClusterSpec, timeout: float = DEFAULT_CONNECT_TIMEOUT) -> Iterator[Any]:
    """A Dask `Client` for `spec`: a new `LocalCluster` (one thread per worker
    process, closed afterwards), or the scheduler at the address. An address
    that does not answer within `timeout` seconds is bad input."""
    distributed = _distributed()
    cluster = None
    try:
        if spec.workers is not None:
            cluster = distributed.LocalCluster(
                n_workers=spec.workers,
                threads_per_worker=1,
                processes=True,
                dashboard_address=":0",
                silence_logs=logging.ERROR,
            )
            client = distributed.Client(cluster, timeout=timeout)
        else:
            try:
                client = distributed.Client(spec.address, timeout=timeout)
            except (OSError, TimeoutError) as exc:
                raise SeecerError(
                    f"--cluster {spec.address}: no Dask scheduler answered within "
                    f"{timeout:g} s ({exc})"
                ) from None
        try:
            yield client
        finally:
            client.close()
    finally:
        if cluster is not None:
            cluster.close()


def dashboard(client: Any) -> str | None:
    """The Dask dashboard's address, when the scheduler runs one (without bokeh
    its page only says to install bokeh: then there is none)."""
    try:
        if "dashboard" not in client.scheduler_info().get("services", {}):
            return None
        if not client.run_on_scheduler(_has_bokeh):
            return None
        return str(client.dashboard_link)
    except Exception:  # noqa: BLE001 - a missing dashboard is no error
        return None


def _has_bokeh() -> bool:
    import importlib.util

    return importlib.util.find_spec("bokeh") is not None


# ---------------------------------------------------------------- the job


@dataclass(frozen=True)
class Job:
    """What a worker needs to verify the plan: file names as the client shows them
    (relative to `cwd` unless absolute), their texts, and the options."""

    key: str  # content hash of everything below
    cwd: str
    plan: tuple[str, ...]  # the plan files (or a system .asd), read in order
    env: str
    binding: str | None
    include: tuple[str, ...]
    files: tuple[tuple[str, str], ...]  # (name, text) of the plan, binding, environment
    options: Any  # PlanOptions
    # How the plan is read: the --entry given, the reader's features, --strict.
    reading: tuple[str, tuple[str, ...] | None, bool] = ("main", None, False)


def job_for(
    plan: str | Sequence[str],
    env: str,
    binding: str | None,
    include: Sequence[str],
    options: Any,
    env_files: Sequence[str],
    reading: tuple[str, tuple[str, ...] | None, bool] = ("main", None, False),
) -> Job:
    """The job of a verification: `env_files` are the files the environment
    loaded (`Domain.files`); seecer's own foundations are not sent (every worker
    has them). `reading` is how the plan is read (`--entry`, features, `--strict`).
    A system `.asd` is sent alone: its components are read where the worker runs,
    so workers on other machines need them at the same paths."""
    plans = (plan,) if isinstance(plan, str) else tuple(plan)
    names = [*plans, *([binding] if binding else []), *env_files]
    builtin = os.path.realpath(FOUNDATIONS_DIR)
    files: list[tuple[str, str]] = []
    for name in dict.fromkeys(names):
        if os.path.realpath(name).startswith(builtin + os.sep):
            continue
        files.append((name, Path(name).read_text(encoding="utf-8")))
    # jobs: one process per worker; started: the client's clock, not a worker's (the
    # run's one deadline is kept by the client, see `verify`)
    options = replace(options, jobs=1, split_at=None, started=None)
    digest = hashlib.sha256()
    for part in (os.getcwd(), *plans, env, binding or "", *include, repr(options), repr(reading)):
        digest.update(part.encode() + b"\0")
    for name, text in files:
        digest.update(name.encode() + b"\0" + text.encode() + b"\0")
    return Job(
        digest.hexdigest(),
        os.getcwd(),
        plans,
        env,
        binding,
        tuple(include),
        tuple(files),
        options,
        reading,
    )


def _lost_errors(distributed: Any) -> tuple[type[BaseException], ...]:
    """The exceptions by which a future says the cluster lost its task."""
    import asyncio

    from distributed import client as dclient
    from distributed.comm import CommClosedError

    kinds: list[type[BaseException]] = [
        distributed.KilledWorker,
        asyncio.CancelledError,
        CommClosedError,
        TimeoutError,
    ]
    for name in ("FutureCancelledError", "CancelledError"):
        kind = getattr(dclient, name, None)
        if isinstance(kind, type) and issubclass(kind, BaseException):
            kinds.append(kind)
    return tuple(kinds)
