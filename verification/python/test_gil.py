"""The long calls release the GIL: while one Python thread is inside a closed-loop computation,
another keeps running Python. (Not a speed assertion: it compares the longest pause of the main
thread with the length of the call it overlaps; with the GIL held the main thread would be frozen
for the whole call. Speed itself is measured by benchmarks/python_threads.py.)"""
import threading
import time

from conftest import SCENARIOS


def longest_pause_during(call):
    done = threading.Event()
    span = {}

    def worker():
        span["start"] = time.perf_counter()
        call()
        span["end"] = time.perf_counter()
        done.set()

    th = threading.Thread(target=worker)
    last = time.perf_counter()
    pauses = []
    th.start()
    while not done.is_set():
        now = time.perf_counter()
        pauses.append((last, now))
        last = now
    th.join()
    # Every pause of the main thread that overlaps the call (one that straddles it counts whole).
    overlapping = [b - a for a, b in pauses if b > span["start"] and a < span["end"]]
    return span["end"] - span["start"], max(overlapping, default=0.0), len(overlapping)


def test_a_margin_search_releases_the_gil(tubempc):
    s = tubempc.load_scenario(SCENARIOS / "section4_is_mpc.yaml")
    length, pause, iterations = longest_pause_during(
        lambda: tubempc.margin_cell(s, "restricted-is-mpc", "eq18", "random", precision=0.1, seeds=3, threads=1))
    assert length > 0.2, "the call is too short to tell"
    assert iterations > 100 and pause < 0.5 * length, (length, pause, iterations)


def test_a_batch_of_runs_releases_the_gil(tubempc):
    s = tubempc.load_scenario(SCENARIOS / "section4_is_mpc.yaml")
    # One closed loop long enough to tell (above 0.05 s): the horizon grows until it is, so that a
    # faster machine does not turn the check into a precondition failure.
    for horizon in (300, 400, 500, 600):
        s.horizon = horizon
        start = time.perf_counter()
        tubempc.run(s)
        one = time.perf_counter() - start
        if one > 0.05:
            break
    length, pause, iterations = longest_pause_during(lambda: [tubempc.run(s) for _ in range(4)])
    # With the GIL held the main thread would stop for a whole run at a time.
    assert one > 0.05 and iterations > 100 and pause < 0.5 * one, (one, length, pause, iterations)
