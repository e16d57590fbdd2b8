"""Under load: bounded concurrency, a bounded queue (then 503 + Retry-After), a deadline (504), thread counts."""

import asyncio
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

from api_support import StandInGenerator, serving
from service.api.admission import Admission
from service.api.errors import RequestTimeout, ServiceBusy
from service.api.server import plan
from service.api.settings import Settings, available_cores, threads_per_model_call

# ---------------------------------------------------------------- admission control


def test_no_more_calls_run_at_once_than_there_are_slots():
    running, most = 0, 0
    lock = threading.Lock()

    def call():
        nonlocal running, most
        with lock:
            running += 1
            most = max(most, running)
        time.sleep(0.02)
        with lock:
            running -= 1

    async def main():
        admission = Admission(max_concurrency=2, queue_size=10)
        deadline = asyncio.get_running_loop().time() + 10
        await asyncio.gather(*(admission.run(deadline, call) for _ in range(8)))
        admission.close()

    asyncio.run(main())
    assert most == 2


def test_a_full_queue_refuses_at_once():
    async def main():
        admission = Admission(max_concurrency=1, queue_size=1, retry_after_s=3)
        deadline = asyncio.get_running_loop().time() + 10
        running = asyncio.ensure_future(admission.run(deadline, time.sleep, 0.2))
        await asyncio.sleep(0.05)
        queued = asyncio.ensure_future(admission.run(deadline, time.sleep, 0))
        await asyncio.sleep(0.01)
        with pytest.raises(ServiceBusy) as busy:
            await admission.run(deadline, time.sleep, 0)
        assert busy.value.retry_after_s == 3
        await asyncio.gather(running, queued)
        admission.close()

    asyncio.run(main())


def test_a_call_past_its_deadline_times_out_but_keeps_its_slot_until_it_ends():
    async def main():
        admission = Admission(max_concurrency=1, queue_size=4)
        loop = asyncio.get_running_loop()
        with pytest.raises(RequestTimeout):
            await admission.run(loop.time() + 0.05, time.sleep, 0.3)
        assert admission.running == 1  # the thread still runs: its slot is not given to another call
        with pytest.raises(RequestTimeout):  # waiting for that slot past this deadline
            await admission.run(loop.time() + 0.05, time.sleep, 0)
        await asyncio.sleep(0.4)
        assert admission.running == 0 and admission.waiting == 0
        assert await admission.run(loop.time() + 1, sum, [1, 2]) == 3
        admission.close()

    asyncio.run(main())


# ---------------------------------------------------------------- over HTTP


def test_past_the_queue_a_request_gets_503_with_retry_after():
    with serving(max_concurrency=1, queue_size=0, retry_after_s=2) as client:
        client.app.state.models.generator = StandInGenerator(delay_s=0.5)
        with ThreadPoolExecutor(2) as pool:
            first = pool.submit(client.post, "/generate", json={"prompt": "a skirt", "seed": 1})
            time.sleep(0.2)
            second = client.post("/generate", json={"prompt": "a skirt", "seed": 1})
            assert first.result().status_code == 200
        assert second.status_code == 503
        assert second.headers["retry-after"] == "2" and "busy" in second.json()["detail"]


def test_excess_requests_wait_in_the_queue_and_are_served():
    with serving(max_concurrency=1, queue_size=8) as client:
        client.app.state.models.generator = StandInGenerator(delay_s=0.05)
        with ThreadPoolExecutor(6) as pool:
            responses = list(pool.map(lambda s: client.post("/generate", json={"prompt": "a", "seed": s}), range(6)))
        assert [r.status_code for r in responses] == [200] * 6


def test_a_request_past_the_timeout_is_504():
    with serving(request_timeout_s=0.2) as client:
        client.app.state.models.generator = StandInGenerator(delay_s=1.0)
        started = time.perf_counter()
        response = client.post("/generate", json={"prompt": "a skirt"})
        assert response.status_code == 504 and "timed out" in response.json()["detail"]
        assert time.perf_counter() - started < 0.9
        assert "sewingldm_model_calls_running 1" in client.get("/metrics").text


# ---------------------------------------------------------------- threads


def test_threads_are_shared_out_so_they_never_exceed_the_cores():
    assert threads_per_model_call(workers=1, max_concurrency=1, cores=8) == 8
    assert threads_per_model_call(workers=2, max_concurrency=2, cores=8) == 2
    assert threads_per_model_call(workers=16, max_concurrency=1, cores=8) == 1
    cores = available_cores()
    for env in ({}, {"WORKERS": "64"}, {"ORT_THREADS": "512"}, {"WORKERS": "2", "MAX_CONCURRENCY": "3", "ORT_THREADS": "9"}):
        served = plan(env)
        assert int(served["WORKERS"]) * int(served["MAX_CONCURRENCY"]) * int(served["ORT_THREADS"]) <= max(cores, 1)


@pytest.mark.parametrize("name, value", [("WORKERS", "0"), ("QUEUE_SIZE", "-1"), ("REQUEST_TIMEOUT_S", "nan"), ("MAX_CONCURRENCY", "two")])
def test_bad_settings_fail_at_startup_with_the_variable_named(name, value):
    with pytest.raises(ValueError, match=name):
        Settings.from_env({name: value})


def test_settings_from_the_environment():
    settings = Settings.from_env({"API_KEY": "k", "CORS_ORIGINS": "https://a.example, https://b.example", "QUEUE_SIZE": "3"})
    assert settings.api_key == "k" and settings.queue_size == 3
    assert settings.cors_origins == ("https://a.example", "https://b.example")
    assert Settings.from_env({}).api_key is None and Settings.from_env({}).cors_origins == ()
