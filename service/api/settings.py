"""The service's settings, read once from environment variables (documented in README.md)."""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from ..inference.models import MODEL_DIR

MAX_BODY_BYTES = 10 * 1024 * 1024  # a request body (JSON or multipart with its uploads) is at most 10 MB


def available_cores() -> int:
    """CPU cores this process may run on (its affinity, not the machine's count)."""
    try:
        return len(os.sched_getaffinity(0)) or 1
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def threads_per_model_call(workers: int, max_concurrency: int, cores: int | None = None) -> int:
    """onnxruntime intra-op threads of one model call, so that workers x concurrent calls x threads <= cores."""
    cores = cores or available_cores()
    return max(1, cores // max(1, workers * max_concurrency))


def _int(env: Mapping[str, str], name: str, default: int, low: int) -> int:
    raw = env.get(name, "").strip()
    if not raw:
        return default
    try:
        value = int(raw)
    except ValueError:
        raise ValueError(f"{name} must be an integer, not {raw!r}") from None
    if value < low:
        raise ValueError(f"{name} must be at least {low}, not {value}")
    return value


def _float(env: Mapping[str, str], name: str, default: float, low: float) -> float:
    raw = env.get(name, "").strip()
    if not raw:
        return default
    try:
        value = float(raw)
    except ValueError:
        raise ValueError(f"{name} must be a number, not {raw!r}") from None
    if not value >= low:  # also rejects nan
        raise ValueError(f"{name} must be at least {low}, not {value}")
    return value


@dataclass(frozen=True)
class Settings:
    """How one worker process serves: limits, security, where the models are."""

    api_key: str | None = None  # API_KEY: when set, the model endpoints need the header X-API-Key
    cors_origins: tuple[str, ...] = ()  # CORS_ORIGINS: comma-separated origins a browser may call from
    workers: int = 1  # WORKERS: processes serving the app (each loads its own models)
    max_concurrency: int = 1  # MAX_CONCURRENCY: model calls running at once in a worker (default: cores // WORKERS)
    queue_size: int = 16  # QUEUE_SIZE: requests that may wait for a model call; past it 503 + Retry-After
    request_timeout_s: float = 30.0  # REQUEST_TIMEOUT_S: a request's wait plus model time; past it 504
    retry_after_s: int = 1  # RETRY_AFTER_S: the Retry-After of a 503 when the queue is full
    threads: int | None = 1  # ORT_THREADS: onnxruntime threads per model call (from_env: cores shared out)
    model_dir: Path = MODEL_DIR
    log_level: str = "INFO"  # LOG_LEVEL

    @classmethod
    def from_env(cls, env: Mapping[str, str] | None = None) -> Settings:
        env = os.environ if env is None else env
        workers = _int(env, "WORKERS", 1, 1)
        # Default: one single-threaded model call per core. For small models this beats one call on every
        # core (onnxruntime's spinning threads lose to a shared machine); MAX_CONCURRENCY=1 gives a call all cores.
        max_concurrency = _int(env, "MAX_CONCURRENCY", max(1, available_cores() // workers), 1)
        threads = _int(env, "ORT_THREADS", 0, 0) or threads_per_model_call(workers, max_concurrency)
        return cls(
            api_key=env.get("API_KEY") or None,
            cors_origins=tuple(o.strip() for o in env.get("CORS_ORIGINS", "").split(",") if o.strip()),
            workers=workers,
            max_concurrency=max_concurrency,
            queue_size=_int(env, "QUEUE_SIZE", 16, 0),
            request_timeout_s=_float(env, "REQUEST_TIMEOUT_S", 30.0, 0.001),
            retry_after_s=_int(env, "RETRY_AFTER_S", 1, 0),
            threads=min(threads, available_cores()),
            model_dir=Path(env.get("MODEL_DIR") or MODEL_DIR),
            log_level=(env.get("LOG_LEVEL") or "INFO").upper(),
        )
