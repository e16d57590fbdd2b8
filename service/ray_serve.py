"""Scale-out: the same FastAPI app as a Ray Serve deployment, replicas spread over the machines of a Ray cluster.

    serve run service.ray_serve:deployment                      # one replica, on a local Ray
    serve run service.ray_serve:build replicas=4 cpus_per_replica=2

Each replica is one process that builds the app on its own machine (`create_app`, evaluated there) and
so loads its own models at startup, exactly as a uvicorn worker does; settings come from the same
environment variables (pass them with Ray's runtime_env). docs/scale_out.md says how to run a cluster.
Needs the optional extra `ray` (pip install -e '.[ray]').
"""

from __future__ import annotations

import os

from ray import serve
from ray.serve import Application

from .api.settings import Settings
from .app import create_app


@serve.deployment(ray_actor_options={"num_cpus": 1})
@serve.ingress(create_app)  # a function: Ray calls it on each replica, never ships a built app
class SewingLDMReplica:
    """One replica of the service: the FastAPI app with its own models, admission control and metrics."""


def build(args: dict[str, str]) -> Application:
    """Ray Serve application builder: `replicas`, `cpus_per_replica`, `max_queued_requests` (beyond: 503)."""
    replicas = int(args.get("replicas", 1))
    cpus = max(1, int(float(args.get("cpus_per_replica", 1))))
    settings = Settings.from_env({**os.environ, "ORT_THREADS": str(cpus)})
    return SewingLDMReplica.options(
        num_replicas=replicas,
        ray_actor_options={"num_cpus": cpus, "runtime_env": {"env_vars": {"ORT_THREADS": str(cpus), "WORKERS": "1"}}},
        # a replica takes what its own admission control can hold; Ray's router queues the rest, then answers 503
        max_ongoing_requests=settings.max_concurrency + settings.queue_size,
        max_queued_requests=int(args.get("max_queued_requests", 100)),
    ).bind()


deployment = build({})
