"""The GIL is released while simulating: two Python threads run their scenarios at once, and
each gets the result a single run gets."""
import threading
import time

import numpy as np

from conftest import data


def test_two_threads_simulate_concurrently_with_the_results_of_one(ecpd, monkeypatch):
    alone = ecpd.simulate(data("short.yaml"))
    alone_pushed = ecpd.simulate(data("short.yaml"), disturbances__0__magnitude=-20)
    barrier = threading.Barrier(2)
    spans, results, errors = {}, {}, []
    library = ecpd._ecpd._simulate

    def timed(*args):  # the span of the library call alone, per thread
        start = time.perf_counter()
        out = library(*args)
        spans[threading.current_thread().name] = (start, time.perf_counter())
        return out

    monkeypatch.setattr(ecpd._ecpd, "_simulate", timed)

    def run(key, **overrides):
        try:
            barrier.wait()
            results[key] = ecpd.simulate(data("short.yaml"), **overrides)
        except Exception as e:  # noqa: BLE001 (reported below)
            errors.append(e)

    threads = [threading.Thread(target=run, args=("a",), name="a"),
               threading.Thread(target=run, args=("b",), kwargs={"disturbances__0__magnitude": -20}, name="b")]
    for t in threads:
        t.start()
    # Meanwhile this thread runs Python, noting when: were the GIL held by a running
    # simulation, no note could fall inside its library call.
    notes = []
    while any(t.is_alive() for t in threads):
        notes.append(time.perf_counter())
    for t in threads:
        t.join()
    assert not errors, errors
    # Concurrent: the two library calls overlap, and this thread ran all through each: its
    # longest pause inside a call is a small part of the call. (A recorded span may end late,
    # when another thread takes the GIL first, so the overlap alone would not show it.)
    (a0, a1), (b0, b1) = spans["a"], spans["b"]
    assert min(a1, b1) > max(a0, b0), spans
    for start, end in spans.values():
        inside = [start] + [n for n in notes if start < n < end] + [end]
        longest_pause = max(later - earlier for earlier, later in zip(inside, inside[1:]))
        assert longest_pause < 0.5 * (end - start), (longest_pause, end - start)
    for key, expected in (("a", alone), ("b", alone_pushed)):
        for name, column in expected.trace.items():
            np.testing.assert_array_equal(results[key].trace[name], column, err_msg=f"{key}: {name}")
    assert not np.array_equal(results["a"].trace["L"], results["b"].trace["L"])
