"""Prometheus metrics of one worker process, in the text exposition format (version 0.0.4).

Requests by endpoint (the route's path template), method and status; a latency histogram per endpoint;
requests in flight; and, read from the admission control when scraped, the queue length and running calls.
Everything is updated on the event loop's thread, so no lock is needed.
"""

from __future__ import annotations

import bisect
from collections import defaultdict
from dataclasses import dataclass, field

CONTENT_TYPE = "text/plain; version=0.0.4; charset=utf-8"
LATENCY_BUCKETS_S = (0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0, 30.0, 60.0)


@dataclass
class _Histogram:
    counts: list[int] = field(default_factory=lambda: [0] * len(LATENCY_BUCKETS_S))  # per bucket, not cumulative
    total: float = 0.0
    count: int = 0

    def observe(self, seconds: float) -> None:
        index = bisect.bisect_left(LATENCY_BUCKETS_S, seconds)
        if index < len(self.counts):
            self.counts[index] += 1
        self.total += seconds
        self.count += 1


def _label(value: str) -> str:
    return value.replace("\\", "\\\\").replace("\n", "\\n").replace('"', '\\"')


class Metrics:
    """The counters, histograms and gauges of the service."""

    def __init__(self, prefix: str = "sewingldm"):
        self.prefix = prefix
        self.requests: dict[tuple[str, str, int], int] = defaultdict(int)
        self.latency: dict[str, _Histogram] = defaultdict(_Histogram)
        self.in_flight = 0

    def observe(self, endpoint: str, method: str, status: int, seconds: float) -> None:
        self.requests[(endpoint, method, status)] += 1
        self.latency[endpoint].observe(seconds)

    def render(self, gauges: dict[str, tuple[str, float]]) -> str:
        """The exposition text; `gauges` adds name -> (help, value) read at scrape time."""
        p = self.prefix
        lines = [f"# HELP {p}_http_requests_total HTTP requests by endpoint, method and status code.",
                 f"# TYPE {p}_http_requests_total counter"]
        for (endpoint, method, status), count in sorted(self.requests.items()):
            lines.append(f'{p}_http_requests_total{{endpoint="{_label(endpoint)}",method="{method}",status="{status}"}} {count}')
        lines += [f"# HELP {p}_http_request_duration_seconds Time from the request's arrival to its response's end.",
                  f"# TYPE {p}_http_request_duration_seconds histogram"]
        for endpoint, histogram in sorted(self.latency.items()):
            name, label = f"{p}_http_request_duration_seconds", f'endpoint="{_label(endpoint)}"'
            cumulative = 0
            for bound, count in zip(LATENCY_BUCKETS_S, histogram.counts):
                cumulative += count
                lines.append(f'{name}_bucket{{{label},le="{bound}"}} {cumulative}')
            lines.append(f'{name}_bucket{{{label},le="+Inf"}} {histogram.count}')
            lines.append(f"{name}_sum{{{label}}} {histogram.total:.6f}")
            lines.append(f"{name}_count{{{label}}} {histogram.count}")
        gauges = {"http_requests_in_flight": ("HTTP requests being handled.", self.in_flight), **gauges}
        for name, (help_text, value) in gauges.items():
            lines += [f"# HELP {p}_{name} {help_text}", f"# TYPE {p}_{name} gauge", f"{p}_{name} {value:g}"]
        return "\n".join(lines) + "\n"
