"""The request middleware: a request id (X-Request-ID, echoed), metrics and one access-log line per request."""

from __future__ import annotations

import logging
import re
import time
import uuid

from starlette.types import ASGIApp, Message, Receive, Scope, Send

from .errors import BODY_TOO_LARGE, error_body
from .logs import request_id
from .metrics import Metrics
from .settings import MAX_BODY_BYTES

access_log = logging.getLogger("sewingldm.access")

_REQUEST_ID = re.compile(r"^[A-Za-z0-9._:\-]{1,128}$")  # a client's id is kept only when it is a plain token


class RequestContextMiddleware:
    """Pure ASGI (no per-request task, unlike BaseHTTPMiddleware), outermost of the app's own middleware."""

    def __init__(self, app: ASGIApp, metrics: Metrics):
        self.app = app
        self.metrics = metrics

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        incoming = next((v.decode("latin-1") for k, v in scope["headers"] if k == b"x-request-id"), "")
        rid = incoming if _REQUEST_ID.match(incoming) else uuid.uuid4().hex
        token = request_id.set(rid)
        started = time.perf_counter()
        status = 500

        async def send_with_id(message: Message) -> None:
            nonlocal status
            if message["type"] == "http.response.start":
                status = message["status"]
                message["headers"] = [*message.get("headers", []), (b"x-request-id", rid.encode("latin-1"))]
            await send(message)

        self.metrics.in_flight += 1
        try:
            await self.app(scope, receive, send_with_id)
        finally:
            self.metrics.in_flight -= 1
            seconds = time.perf_counter() - started
            route = scope.get("route")
            endpoint = getattr(route, "path", None) or "unmatched"
            self.metrics.observe(endpoint, scope["method"], status, seconds)
            access_log.info("request", extra={"fields": {
                "method": scope["method"], "path": scope["path"], "endpoint": endpoint,
                "status": status, "duration_ms": round(seconds * 1000, 3),
            }})
            request_id.reset(token)


class DeclaredBodySizeMiddleware:
    """A body whose Content-Length is over the limit gets the JSON 413 at once, before anything reads it.

    FastAPI's `max_body_size` enforces the limit while a body streams in (its 413 goes through the error
    handlers); for a declared length over the limit Starlette would answer in plain text instead.
    """

    def __init__(self, app: ASGIApp, max_body_size: int = MAX_BODY_BYTES):
        self.app = app
        self.max_body_size = max_body_size

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http":
            declared = next((v for k, v in scope["headers"] if k == b"content-length"), b"")
            if declared.isdigit() and int(declared) > self.max_body_size:
                response = error_body(413, BODY_TOO_LARGE)
                await response(scope, receive, send)
                return
        await self.app(scope, receive, send)
