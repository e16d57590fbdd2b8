"""Bounded concurrency for the CPU work of requests (model calls, validation, image decoding).

At most `max_concurrency` calls run at once, in a thread pool of that size; up to `queue_size` more wait
for a slot; past that a request is refused at once (`ServiceBusy`: 503 with Retry-After). A request that
is not done by its deadline gets `RequestTimeout` (504). A call that outlives its request keeps its slot
until it really ends, so the bound holds for the CPU and not only for the HTTP requests.
"""

from __future__ import annotations

import asyncio
import contextvars
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any, TypeVar

from .errors import RequestTimeout, ServiceBusy

T = TypeVar("T")


class Admission:
    """The slots, the queue and the thread pool of one worker process."""

    def __init__(self, max_concurrency: int, queue_size: int, retry_after_s: int = 1):
        self.max_concurrency = max_concurrency
        self.queue_size = queue_size
        self.retry_after_s = retry_after_s
        self.waiting = 0  # requests in the queue
        self.running = 0  # calls holding a slot
        self._slots = asyncio.Semaphore(max_concurrency)
        self._executor = ThreadPoolExecutor(max_concurrency, thread_name_prefix="model-call")

    async def run(self, deadline: float, fn: Callable[..., T], *args: Any) -> T:
        """`fn(*args)` in the pool once a slot is free; `deadline` is in the event loop's clock (`loop.time()`)."""
        loop = asyncio.get_running_loop()
        if self._slots.locked() and self.waiting >= self.queue_size:
            raise ServiceBusy(self.retry_after_s)
        self.waiting += 1
        try:
            async with asyncio.timeout_at(deadline):
                await self._slots.acquire()
        except TimeoutError:
            raise RequestTimeout("the request timed out waiting in the queue") from None
        finally:
            self.waiting -= 1
        self.running += 1
        # The call runs in the request's context, so that its logs carry the request id.
        future = loop.run_in_executor(self._executor, contextvars.copy_context().run, fn, *args)
        future.add_done_callback(self._release)
        try:
            return await asyncio.wait_for(asyncio.shield(future), max(0.0, deadline - loop.time()))
        except TimeoutError:
            raise RequestTimeout("the request timed out while its model call was running") from None

    def _release(self, future: asyncio.Future) -> None:
        self.running -= 1
        self._slots.release()
        if not future.cancelled():
            future.exception()  # retrieved: a call that outlived its request must not warn "never retrieved"

    def close(self) -> None:
        self._executor.shutdown(wait=False, cancel_futures=True)
