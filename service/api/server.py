"""`sewingldm serve`: uvicorn on HOST:PORT with WORKERS processes, threads shared out so none exceed the cores.

Each worker runs up to MAX_CONCURRENCY model calls at once, each with ORT_THREADS onnxruntime threads.
Unless ORT_THREADS is set, it is cores // (WORKERS x MAX_CONCURRENCY), at least 1; WORKERS x MAX_CONCURRENCY
itself is capped at the cores, so the service never runs more inference threads than the machine has.
"""

from __future__ import annotations

import logging
import os

from .logs import LOG_CONFIG, configure_logging
from .settings import Settings, available_cores

log = logging.getLogger("sewingldm.server")


def plan(env: dict[str, str]) -> dict[str, str]:
    """The environment the workers get: WORKERS and MAX_CONCURRENCY capped to the cores, ORT_THREADS shared out."""
    settings = Settings.from_env(env)  # checks every value
    cores = available_cores()
    concurrency = min(settings.max_concurrency, cores)
    workers = max(1, min(settings.workers, cores // concurrency))
    threads = max(1, min(settings.threads or 1, cores // (workers * concurrency)))
    if (workers, concurrency) != (settings.workers, settings.max_concurrency):
        log.warning("capped to the cores", extra={"fields": {
            "cores": cores, "workers": workers, "max_concurrency": concurrency,
            "asked": {"workers": settings.workers, "max_concurrency": settings.max_concurrency}}})
    return {**env, "WORKERS": str(workers), "MAX_CONCURRENCY": str(concurrency), "ORT_THREADS": str(threads)}


def main() -> int:
    import uvicorn

    configure_logging(os.environ.get("LOG_LEVEL", "INFO").upper())
    os.environ.update(plan(dict(os.environ)))  # inherited by the worker processes
    host, port, workers = os.environ.get("HOST", "127.0.0.1"), int(os.environ.get("PORT", "8000")), int(os.environ["WORKERS"])
    log.info("serving", extra={"fields": {"host": host, "port": port, "workers": workers,
                                          "max_concurrency": int(os.environ["MAX_CONCURRENCY"]),
                                          "ort_threads": int(os.environ["ORT_THREADS"])}})
    uvicorn.run("service.app:app", host=host, port=port, workers=workers, log_config=LOG_CONFIG, access_log=False,
                timeout_graceful_shutdown=10)
    return 0
