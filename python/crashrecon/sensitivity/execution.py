"""Where a study's simulations run: locally through the engine's parallel batch, or on Dask.

A study hands :meth:`Runner.batch` one spec, the dotted paths it varies and an (N, P)
value matrix, exactly as :func:`crashrecon.engine.batch`; the runner splits the rows into
chunks, runs them (local: the Rust thread pool; Dask: one task per chunk, each a
single-threaded batch, ``--scheduler tcp://HOST:PORT`` or ``--dask-local N``), reports
progress, and joins the chunks back into the arrays one ``engine.batch`` call would give.
Each sample is simulated on its own from the same spec, so the result does not depend on
chunking, thread count or worker — local and Dask runs are bit-identical for the same
seed (the samples are drawn on the client).

Failures are loud, never absorbed. A sample the core rejects or that goes non-finite keeps
its row with the core's status (any status but 0 "at rest" and 1 "time limit" is a failure,
so codes the core adds later count too) and message; the runner counts every status
(:attr:`RunStats.status`), and a study whose failed samples exceed
:attr:`ExecutionConfig.max_failure_fraction` (default :data:`MAX_FAILURE_FRACTION`) stops
with :class:`TooManyFailures` (a user error: the inputs reach models the engine cannot run).
A chunk whose task raises (a lost worker, say) is run again, up to
:attr:`ExecutionConfig.retries` times, locally and on Dask alike; every failed attempt is
recorded (:attr:`RunStats.failed_attempts`) and reported by the study. A chunk that fails on
every attempt stops the study with :class:`ChunkFailure` once the other chunks are done (and
stored): its rows are never handed to a study as if they were results.

Resuming: with a results store (:class:`ResultsStore`, one append-only file) every
finished chunk is written at once under a key that hashes the engine version, the spec,
the paths and the chunk's values. A rerun of the same study finds its chunks there and
only computes the missing ones; a record cut short by an interruption is ignored.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import struct
import threading
import time
import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import CrashreconError

__all__ = [
    "MAX_FAILURE_FRACTION",
    "STATUS_AT_REST",
    "STATUS_EXECUTION_FAILED",
    "STATUS_NAMES",
    "STATUS_TIME_LIMIT",
    "ChunkFailure",
    "ExecutionConfig",
    "ResultsStore",
    "Runner",
    "TooManyFailures",
    "check_failures",
    "failed",
    "merge_chunks",
    "status_counts",
]

#: Status of a sample that came to rest before ``t_max``: the only one with a rest pose.
STATUS_AT_REST = 0
#: Status of a sample still moving at ``t_max``: its summaries are the pose at ``t_max``.
STATUS_TIME_LIMIT = 1
#: Status of a sample whose chunk could not be run at all.
STATUS_EXECUTION_FAILED = 4

#: Default largest fraction of failed samples a study accepts (1 %): beyond it the
#: inputs reach models the engine cannot run often enough that statistics over the rest
#: describe a truncated input distribution.
MAX_FAILURE_FRACTION = 0.01

#: Status code → meaning (0–3 and 5 from the core, see ``docs/engine-api.md``).
STATUS_NAMES = {
    0: "at rest",
    1: "time limit",
    2: "numerical failure",
    3: "invalid model",
    STATUS_EXECUTION_FAILED: "execution failure",
    5: "non-finite input",
}

def failed(status: np.ndarray) -> np.ndarray:
    """Which samples failed: every status but at rest and time limit (new codes included)."""
    return ~np.isin(np.asarray(status), (STATUS_AT_REST, STATUS_TIME_LIMIT))


def status_counts(status: np.ndarray) -> dict[str, int]:
    """Samples per status, by name (an unknown code by its number)."""
    values, counts = np.unique(np.asarray(status, dtype=np.int64), return_counts=True)
    return {STATUS_NAMES.get(int(s), f"status {int(s)}"): int(c) for s, c in zip(values, counts)}


class TooManyFailures(CrashreconError):
    """More failed samples than the study accepts (exit code 2: the inputs are the cause)."""


class ChunkFailure(RuntimeError):
    """A chunk failed on every attempt (exit code 1: the execution, not the input, failed)."""


class InjectedFailure(RuntimeError):
    """Raised inside a chunk task by :attr:`ExecutionConfig.inject_failure` (tests)."""


def check_failures(status: np.ndarray, errors: Sequence[str | None], max_fraction: float, what: str) -> None:
    """Raise :class:`TooManyFailures` when more than ``max_fraction`` of ``status`` failed."""
    bad = failed(status)
    n, k = len(bad), int(bad.sum())
    if n == 0 or k <= max_fraction * n:
        return
    counts = {name: c for name, c in status_counts(np.asarray(status)[bad]).items()}
    first = sorted({e for e, b in zip(errors, bad) if b and e})[:3]
    raise TooManyFailures(
        f"{what}: {k} of {n} samples failed ({', '.join(f'{name}: {c}' for name, c in counts.items())}), more than "
        f"the {100 * max_fraction:g} % accepted (--max-failures {max_fraction:g})"
        + (f"; first errors: {' | '.join(first)}" if first else "")
        + ". Narrow the input ranges, or accept more failures with --max-failures.")


_ARRAYS = ("status", "rest_pose", "rest_time", "path_length", "final_velocity", "impact_count", "impact_time",
           "delta_v", "energy", "impact_kind")
_PADDED = {"impact_time": np.nan, "delta_v": np.nan, "energy": np.nan, "impact_kind": -1}


def _spec_text(spec: dict[str, Any]) -> str:
    return json.dumps(spec, allow_nan=False, sort_keys=True, separators=(",", ":"))


def run_chunk(spec_text: str, paths: list[str], values: np.ndarray, threads: int | None,
              fail: bool = False) -> dict[str, Any]:
    """One ``engine.batch`` call on a spec given as JSON text (the Dask task); ``fail``
    raises :class:`InjectedFailure` instead (the test hook, decided on the client)."""
    from crashrecon import _core

    if fail:
        raise InjectedFailure("injected chunk failure (ExecutionConfig.inject_failure)")
    out = dict(_core.batch(spec_text, list(paths), np.ascontiguousarray(values, dtype=np.float64), threads))
    out["error"] = list(out["error"])
    return out


def _failed_chunk(n: int, vehicles: int, message: str) -> dict[str, Any]:
    return {
        "status": np.full(n, STATUS_EXECUTION_FAILED, dtype=np.int8),
        "rest_pose": np.full((n, vehicles, 3), np.nan),
        "rest_time": np.full((n, vehicles), np.nan),
        "path_length": np.full((n, vehicles), np.nan),
        "final_velocity": np.full((n, vehicles, 3), np.nan),
        "impact_count": np.zeros(n, dtype=np.uint32),
        "impact_time": np.full((n, 0), np.nan),
        "delta_v": np.full((n, 0, 2), np.nan),
        "energy": np.full((n, 0), np.nan),
        "impact_kind": np.full((n, 0), -1, dtype=np.int8),
        "error": [message] * n,
    }


def merge_chunks(chunks: Sequence[dict[str, Any]], vehicles: int) -> dict[str, Any]:
    """Join chunk results in order, padding the impact axis to the largest K."""
    if not chunks:
        return _failed_chunk(0, vehicles, "")
    k = max(c["impact_time"].shape[1] for c in chunks)
    out: dict[str, Any] = {}
    for name in _ARRAYS:
        parts = []
        for c in chunks:
            a = c[name]
            if name in _PADDED and a.shape[1] < k:
                pad = [(0, 0), (0, k - a.shape[1])] + [(0, 0)] * (a.ndim - 2)
                a = np.pad(a, pad, constant_values=_PADDED[name])
            parts.append(a)
        out[name] = np.concatenate(parts, axis=0)
    out["error"] = [e for c in chunks for e in c["error"]]
    return out


# --------------------------------------------------------------------------------------
# the results store
# --------------------------------------------------------------------------------------

_MAGIC = b"CRSR\x01"
_HEAD = struct.Struct("<5s32sQ")  # magic, key (sha256), payload length
_TAIL = struct.Struct("<I")  # crc32 of the payload


def _pack(chunk: dict[str, Any]) -> bytes:
    buf = io.BytesIO()
    arrays = {name: chunk[name] for name in _ARRAYS}
    arrays["error"] = np.frombuffer(json.dumps(chunk["error"]).encode("utf-8"), dtype=np.uint8)
    np.savez(buf, **arrays)
    return buf.getvalue()


def _unpack(payload: bytes) -> dict[str, Any]:
    with np.load(io.BytesIO(payload), allow_pickle=False) as data:
        out = {name: data[name] for name in _ARRAYS}
        out["error"] = json.loads(bytes(data["error"]).decode("utf-8"))
    return out


class ResultsStore:
    """Append-only file of finished chunks, keyed by content (module doc).

    Record: magic, 32-byte key, payload length, payload (``.npz`` bytes), CRC-32. Reading
    stops at the first incomplete or corrupt record; the next append truncates it away.
    """

    def __init__(self, path: str | os.PathLike[str]):
        self.path = Path(path)
        self._index: dict[bytes, tuple[int, int]] = {}
        self._end = 0
        self._lock = threading.Lock()
        if self.path.exists():
            self._scan()

    def _scan(self) -> None:
        with open(self.path, "rb") as f:
            pos = 0
            while True:
                head = f.read(_HEAD.size)
                if len(head) < _HEAD.size:
                    break
                magic, key, length = _HEAD.unpack(head)
                if magic != _MAGIC:
                    break
                payload = f.read(length)
                tail = f.read(_TAIL.size)
                if len(payload) < length or len(tail) < _TAIL.size:
                    break
                if _TAIL.unpack(tail)[0] != zlib.crc32(payload):
                    break
                self._index[key] = (pos + _HEAD.size, length)
                pos += _HEAD.size + length + _TAIL.size
            self._end = pos

    def __len__(self) -> int:
        return len(self._index)

    def __contains__(self, key: bytes) -> bool:
        return key in self._index

    def get(self, key: bytes) -> dict[str, Any] | None:
        """The stored chunk, or None."""
        where = self._index.get(key)
        if where is None:
            return None
        with open(self.path, "rb") as f:
            f.seek(where[0])
            return _unpack(f.read(where[1]))

    def put(self, key: bytes, chunk: dict[str, Any]) -> None:
        """Append a chunk and make it durable."""
        payload = _pack(chunk)
        with self._lock:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            with open(self.path, "r+b" if self.path.exists() else "wb") as f:
                # drop whatever incomplete record an interruption left at the end
                f.seek(self._end)
                f.truncate()
                f.write(_HEAD.pack(_MAGIC, key, len(payload)))
                f.write(payload)
                f.write(_TAIL.pack(zlib.crc32(payload)))
                f.flush()
                os.fsync(f.fileno())
                self._index[key] = (self._end + _HEAD.size, len(payload))
                self._end = f.tell()

    def remove(self) -> None:
        """Delete the file (after a study finished)."""
        self.path.unlink(missing_ok=True)
        self._index.clear()
        self._end = 0


def chunk_key(engine_version: str, spec_text: str, paths: Sequence[str], values: np.ndarray) -> bytes:
    """Content key of one chunk."""
    h = hashlib.sha256()
    h.update(engine_version.encode())
    h.update(b"\0")
    h.update(spec_text.encode())
    h.update(b"\0")
    h.update(json.dumps(list(paths)).encode())
    h.update(b"\0")
    v = np.ascontiguousarray(values, dtype=np.float64)
    h.update(str(v.shape).encode())
    h.update(v.tobytes())
    return h.digest()


# --------------------------------------------------------------------------------------
# the runner
# --------------------------------------------------------------------------------------

#: ``progress(done_samples, total_samples, label)``
Progress = Callable[[int, int, str], None]


@dataclass
class ExecutionConfig:
    """How to run: local (default) or Dask, chunking, resumability, progress."""

    #: address of a running Dask scheduler, ``tcp://HOST:PORT``
    scheduler: str | None = None
    #: start a local Dask cluster with this many worker processes
    dask_local: int | None = None
    #: local: threads of the Rust pool (None: all cores)
    threads: int | None = None
    #: samples per chunk (None: 2048 locally, ~4 tasks per Dask worker thread)
    chunk_size: int | None = None
    #: results store for resuming (None: no store)
    store: str | os.PathLike[str] | None = None
    #: progress callback
    progress: Progress | None = None
    #: reruns of a chunk whose task raised, before the study stops (:class:`ChunkFailure`)
    retries: int = 2
    #: largest fraction of failed samples a study accepts (:func:`check_failures`)
    max_failure_fraction: float = MAX_FAILURE_FRACTION
    #: test hook ``(batch, chunk, attempt) -> bool``: make that attempt's task raise
    inject_failure: Callable[[int, int, int], bool] | None = None

    @property
    def uses_dask(self) -> bool:
        """Whether the study runs on Dask."""
        return self.scheduler is not None or self.dask_local is not None


@dataclass
class RunStats:
    """What a runner did (for reports and the benchmark)."""

    samples: int = 0
    chunks: int = 0
    chunks_reused: int = 0
    chunks_failed: int = 0
    #: chunks that failed at least once and then ran
    chunks_retried: int = 0
    #: every failed attempt: batch, chunk, sample range, attempt, error
    failed_attempts: list[dict[str, Any]] = field(default_factory=list)
    #: samples per status name over every batch
    status: dict[str, int] = field(default_factory=dict)
    seconds: float = 0.0
    batches: int = 0
    where: str = "local"
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def failed_samples(self) -> int:
        """Samples with a failure status, over every batch."""
        return sum(c for name, c in self.status.items() if name not in (STATUS_NAMES[0], STATUS_NAMES[1]))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (for the outputs of a study)."""
        return {"where": self.where, "samples": self.samples, "batches": self.batches, "chunks": self.chunks,
                "chunks_resumed": self.chunks_reused, "chunks_retried": self.chunks_retried,
                "chunks_failed": self.chunks_failed, "failed_attempts": list(self.failed_attempts),
                "status": dict(self.status), "failed_samples": self.failed_samples, "seconds": self.seconds}

    def summary(self) -> str:
        """One line: resumed, retried and failed chunks, samples by status."""
        parts = [f"{self.samples} simulations in {self.chunks} chunks"]
        parts.append(f"{self.chunks_reused} chunks resumed from the partial results file")
        parts.append(f"{len(self.failed_attempts)} failed chunk attempts ({self.chunks_retried} chunks rerun successfully"
                     + (f", {self.chunks_failed} failed on every attempt" if self.chunks_failed else "") + ")")
        parts.append("statuses: " + (", ".join(f"{k}: {v}" for k, v in self.status.items()) or "none"))
        return "; ".join(parts)


class Runner:
    """Runs batches for a study (a context manager: it owns a Dask client if it made one)."""

    def __init__(self, config: ExecutionConfig | None = None, *, client: Any = None):
        self.config = config or ExecutionConfig()
        self.stats = RunStats()
        self._client = client
        self._cluster = None
        self._own_client = False
        self._store = ResultsStore(self.config.store) if self.config.store is not None else None
        from crashrecon import engine

        self._engine_version = engine.version()
        if self._client is None and self.config.uses_dask:
            self._connect()
        if self._client is not None:
            self.stats.where = f"dask {self._address()}"

    # dask ---------------------------------------------------------------------------

    def _connect(self) -> None:
        from distributed import Client, LocalCluster

        if self.config.scheduler is not None:
            self._client = Client(self.config.scheduler)
        else:
            n = int(self.config.dask_local)
            self._cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                         dashboard_address=None)
            self._client = Client(self._cluster)
        self._own_client = True

    def _address(self) -> str:
        try:
            return str(self._client.scheduler.address)
        except Exception:
            return "?"

    def _worker_threads(self) -> int:
        try:
            return max(1, sum(self._client.nthreads().values()))
        except Exception:
            return 1

    def close(self) -> None:
        """Close a client and cluster this runner started."""
        if self._own_client and self._client is not None:
            self._client.close()
            if self._cluster is not None:
                self._cluster.close()
        self._client = None
        self._cluster = None

    def __enter__(self) -> Runner:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def store(self) -> ResultsStore | None:
        """The results store, if any."""
        return self._store

    def describe(self) -> str:
        """``local (2 threads)`` or ``dask tcp://…  (4 worker threads)``."""
        if self._client is not None:
            return f"dask {self._address()} ({self._worker_threads()} worker threads)"
        threads = self.config.threads or os.cpu_count() or 1
        return f"local ({threads} threads)"

    # batches --------------------------------------------------------------------------

    def _chunk_size(self, n: int) -> int:
        if self.config.chunk_size:
            return max(1, int(self.config.chunk_size))
        if self._client is not None:
            return int(min(4096, max(64, -(-n // (4 * self._worker_threads())))))
        return 2048

    def batch(self, spec: dict[str, Any], paths: Sequence[str], values: np.ndarray, label: str = "") -> dict[str, Any]:
        """Like :func:`crashrecon.engine.batch` (same arrays), chunked, stored, maybe on Dask.

        A spec or path the core rejects raises :class:`crashrecon.engine.ModelError`
        before any chunk runs.
        """
        from crashrecon import engine

        values = np.ascontiguousarray(np.asarray(values, dtype=np.float64).reshape(-1, len(paths)))
        n = values.shape[0]
        vehicles = len(spec["vehicles"])
        text = _spec_text(spec)
        paths = list(paths)
        t0 = time.perf_counter()
        # a bad spec or path fails the whole study, at once and locally
        engine.batch(spec, paths, values[:0])
        size = self._chunk_size(n)
        bounds = [(a, min(a + size, n)) for a in range(0, n, size)]
        keys = [chunk_key(self._engine_version, text, paths, values[a:b]) for a, b in bounds]
        chunks: list[dict[str, Any] | None] = [None] * len(bounds)
        done = 0
        if self._store is not None:
            for j, key in enumerate(keys):
                stored = self._store.get(key)
                if stored is not None:
                    chunks[j] = stored
                    done += bounds[j][1] - bounds[j][0]
                    self.stats.chunks_reused += 1
        todo = [j for j in range(len(bounds)) if chunks[j] is None]
        self._report(done, n, label)
        batch_no = self.stats.batches
        hook = self.config.inject_failure
        attempts = 1 + max(0, int(self.config.retries))
        lost: list[int] = []

        def fail_now(j: int, attempt: int) -> bool:
            return bool(hook is not None and hook(batch_no, j, attempt))

        def failed_attempt(j: int, attempt: int, exc: BaseException) -> None:
            a, b = bounds[j]
            self.stats.failed_attempts.append({"batch": batch_no, "label": label, "chunk": j, "samples": [a, b],
                                               "attempt": attempt + 1, "error": f"{type(exc).__name__}: {exc}"})

        def finished(j: int, chunk: dict[str, Any], attempt: int) -> None:
            nonlocal done
            chunks[j] = chunk
            if attempt > 0:
                self.stats.chunks_retried += 1
            if self._store is not None:
                self._store.put(keys[j], chunk)
            done += bounds[j][1] - bounds[j][0]
            self._report(done, n, label)

        def gave_up(j: int) -> None:
            a, b = bounds[j]
            self.stats.chunks_failed += 1
            chunks[j] = _failed_chunk(b - a, vehicles, self.stats.failed_attempts[-1]["error"])
            lost.append(j)

        if self._client is None:
            for j in todo:
                a, b = bounds[j]
                for attempt in range(attempts):
                    try:
                        chunk = run_chunk(text, paths, values[a:b], self.config.threads, fail_now(j, attempt))
                    except Exception as exc:  # recorded, then retried or given up below
                        failed_attempt(j, attempt, exc)
                        continue
                    finished(j, chunk, attempt)
                    break
                else:
                    gave_up(j)
        else:
            self._run_dask(text, paths, values, bounds, todo, attempts, fail_now, failed_attempt, finished, gave_up)
        merged = merge_chunks(chunks, vehicles)  # type: ignore[arg-type]
        self.stats.samples += n
        self.stats.chunks += len(bounds)
        self.stats.batches += 1
        self.stats.seconds += time.perf_counter() - t0
        for name, c in status_counts(merged["status"]).items():
            self.stats.status[name] = self.stats.status.get(name, 0) + c
        if lost:
            first = next(f for f in reversed(self.stats.failed_attempts) if f["chunk"] == lost[0] and f["batch"] == batch_no)
            a, b = bounds[lost[0]]
            raise ChunkFailure(
                f"{label or 'batch'}: {len(lost)} of {len(bounds)} chunks failed on all {attempts} attempts "
                f"(first: chunk {lost[0]}, samples {a}–{b - 1}: {first['error']}); no result was made from the rest"
                + ("; the finished chunks are kept in the partial results file, rerun the same command to resume"
                   if self._store is not None else ""))
        return merged

    def _run_dask(self, text, paths, values, bounds, todo, attempts, fail_now, failed_attempt, finished, gave_up) -> None:
        from distributed import as_completed

        client = self._client
        # hash=False: a fresh key per batch.  With content-hashed keys a batch that scatters the same spec
        # as the previous one reuses its key while the scheduler may still be releasing it, and its
        # chunks are cancelled for 'lost dependencies' (seen once in CI; dask/distributed issue 3703).
        spec_future = client.scatter(text, broadcast=True, hash=False)

        def submit(j: int, attempt: int):
            a, b = bounds[j]
            # retries are ours (counted and reported), not Dask's silent ones
            return client.submit(run_chunk, spec_future, paths, values[a:b], 1, fail_now(j, attempt), retries=0,
                                 pure=False)

        futures = {submit(j, 0): (j, 0) for j in todo}
        pending = as_completed(list(futures))
        for fut in pending:
            j, attempt = futures.pop(fut)
            try:
                chunk = fut.result()
            except Exception as exc:  # recorded, then retried or given up
                failed_attempt(j, attempt, exc)
                if attempt + 1 < attempts:
                    again = submit(j, attempt + 1)
                    futures[again] = (j, attempt + 1)
                    pending.add(again)
                else:
                    gave_up(j)
                continue
            finished(j, chunk, attempt)
        spec_future.release()

    def _report(self, done: int, total: int, label: str) -> None:
        if self.config.progress is not None:
            self.config.progress(done, total, label)
