"""The GIL released while rendering (two renderers at once), progress, cancellation, Ctrl-C."""
import os
import signal
import threading
import time

import numpy as np
import pytest

import fsw


def cores():
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def busy():
    """Why wall-time figures would mean nothing here, or None."""
    if cores() < 2:
        return "needs two cores"
    load = os.getloadavg()[0]
    if load > cores() - 0.5:
        return f"load average {load:.1f} on {cores()} cores: the machine is busy"
    return None


def fourier_pair():
    vol = fsw.marschner_lobb(64)
    return [fsw.Renderer(vol, method="fourier", threads=1) for _ in range(2)]


def test_two_renders_overlap():
    """Two renderers in two Python threads are inside the library at the same time (the GIL
    is released): each render's first progress call waits until the other render has made
    one too. Were the GIL held while rendering, the second render could not start before the
    first returned, and the first would wait in vain. Holds on any number of cores and load."""
    rs = fourier_pair()
    inside = [threading.Event(), threading.Event()]
    met = [False, False]

    def loop(k):
        def progress(f):
            if not inside[k].is_set():
                inside[k].set()
                met[k] = inside[1 - k].wait(timeout=60)

        rs[k].render("iso-solid", size=(512, 512), progress=progress)

    ts = [threading.Thread(target=loop, args=(k,)) for k in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert met == [True, True], "the two renders were never inside the library at once"


def test_two_threads_render_at_once():
    """Two renderers (one worker thread each) in two Python threads: the wall time of the pair
    stays below 1.6x that of one (the best of five tries)."""
    reason = busy()
    if reason:
        pytest.skip(reason)
    rs = fourier_pair()
    frames = 2

    def loop(r, out):
        for i in range(frames):
            r.render("iso-solid", azimuth=10 * i, size=(512, 512), out=out)

    outs = [np.empty((512, 512, 4), np.float32) for _ in rs]
    loop(rs[0], outs[0])  # warm both
    loop(rs[1], outs[1])
    best = float("inf")
    most_cores = 0.0  # CPU seconds per wall second the pair got
    for _ in range(5):
        t0 = time.perf_counter()
        loop(rs[0], outs[0])
        one = time.perf_counter() - t0
        ts = [threading.Thread(target=loop, args=(r, o)) for r, o in zip(rs, outs)]
        t0, c0 = time.perf_counter(), time.process_time()
        for t in ts:
            t.start()
        for t in ts:
            t.join()
        both = time.perf_counter() - t0
        most_cores = max(most_cores, (time.process_time() - c0) / both)
        best = min(best, both / one)
        if best < 1.6:
            break
    if best >= 1.6 and busy():
        pytest.skip(busy())
    # Other processes took the second core (the load average lags): the wall time says
    # nothing then. (That the renders overlap at all is test_two_renders_overlap's.)
    if best >= 1.6 and most_cores < 1.8:
        pytest.skip(f"the pair got {most_cores:.2f} cores of 2: the machine is busy")
    assert best < 1.6, f"two concurrent renders took {best:.2f}x one"
    assert np.array_equal(outs[0], outs[1])


def test_one_renderer_from_two_threads_waits_in_turn(ml41):
    r = fsw.Renderer(ml41, method="classic", threads=1)
    ref = r.render("iso-solid", azimuth=30, size=128)
    got, errors = [], []

    def work():
        try:
            for _ in range(5):
                got.append(r.render("iso-solid", azimuth=30, size=128))
        except Exception as e:  # noqa: BLE001
            errors.append(e)

    ts = [threading.Thread(target=work) for _ in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert not errors and len(got) == 10
    assert all(np.array_equal(g, ref) for g in got)


@pytest.fixture(scope="module")
def long_fourier():
    """A Fourier renderer and a frame size whose render takes a while (many slice batches)."""
    r = fsw.Renderer(fsw.marschner_lobb(64), method="fourier", step=0.25, threads=1)
    return r, (768, 768)


def test_progress_fractions(long_fourier):
    r, size = long_fourier
    seen = []
    r.render("iso-solid", size=size, progress=seen.append)
    assert len(seen) >= 3
    assert seen == sorted(seen) and seen[-1] == 1.0 and 0 <= seen[0]


def test_progress_returning_false_cancels(long_fourier):
    r, size = long_fourier
    seen = []

    def stop(f):
        seen.append(f)
        return False

    t0 = time.perf_counter()
    with pytest.raises(fsw.Cancelled, match="progress callback"):
        r.render("iso-solid", size=size, progress=stop)
    assert len(seen) == 1 and seen[0] < 1
    assert time.perf_counter() - t0 < 5
    assert r.render("iso-solid", size=64)[..., 3].max() > 0  # still usable


def test_progress_exception_cancels_and_is_raised(long_fourier):
    r, size = long_fourier
    calls = []

    def boom(f):
        calls.append(f)
        raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        r.render("iso-solid", size=size, progress=boom)
    assert len(calls) == 1
    with pytest.raises(fsw.InputError, match="progress"):
        r.render("iso-solid", size=64, progress=42)
    assert r.render("iso-solid", size=64)[..., 3].max() > 0


@pytest.mark.skipif(threading.current_thread() is not threading.main_thread(),
                    reason="signals reach the main thread only")
@pytest.mark.parametrize("with_callback", [False, True])
def test_ctrl_c_stops_a_fourier_render(long_fourier, with_callback):
    """SIGINT (Ctrl-C) during a render: the library's cancel flag stops the frame and
    KeyboardInterrupt is raised, with or without a progress callback of the caller's."""
    r, size = long_fourier
    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        pytest.skip("SIGINT is not Python's default handler here")
    t0 = time.perf_counter()
    r.render("iso-solid", size=size)
    full = time.perf_counter() - t0
    seen = []
    started = threading.Event()

    def progress(f):
        seen.append(f)
        started.set()

    def interrupt():
        if with_callback:
            started.wait(10)
        else:
            time.sleep(min(0.05, full / 10))
        os.kill(os.getpid(), signal.SIGINT)

    killer = threading.Thread(target=interrupt)
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        killer.start()
        r.render("iso-solid", size=size, progress=progress if with_callback else None)
        time.sleep(2)  # a signal that came too late lands here: the asserts below fail
    took = time.perf_counter() - t0
    killer.join()
    assert took < full * 0.9 + 0.05, f"stopped after {took:.3f} s of a {full:.3f} s frame"
    if with_callback:
        assert seen and seen[-1] < 1.0
    assert r.render("iso-solid", size=64)[..., 3].max() > 0  # still usable


def test_progress_callback_calling_its_renderer_is_refused(ml41):
    r = fsw.Renderer(ml41, method="fourier", threads=1)
    errors = []

    def again(f):
        for call in (lambda: r.render("iso-solid", size=16), lambda: r.stats,
                     lambda: r.options, r.invalidate):
            try:
                call()
            except fsw.Error as e:
                errors.append(str(e))

    r.render("iso-solid", size=64, progress=again)
    assert len(errors) >= 4 and all("re-entrant" in e for e in errors)
