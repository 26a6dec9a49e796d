"""The run's behaviour in the interpreter: Ctrl-C stops it, and a large volume is not copied."""
import os
import subprocess
import sys
import textwrap

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))


def _run(script, timeout=300):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([HERE, env.get("PYTHONPATH", "")])
    return subprocess.run([sys.executable, "-c", textwrap.dedent(script)], capture_output=True, text=True,
                          timeout=timeout, env=env)


def test_sigint_raises_keyboard_interrupt_promptly():
    r = _run("""
        import os, signal, threading, time
        import tubevote
        from conftest import cylinder_mesh
        v, f = cylinder_mesh(radius=10, length=100, segments=200, rings=300)
        sent = []
        def interrupt():
            sent.append(time.monotonic())
            os.kill(os.getpid(), signal.SIGINT)
        threading.Timer(1.0, interrupt).start()
        start = time.monotonic()
        try:
            tubevote.centerline_mesh(v, f, rmax=15, grid_step=0.15)   # about 10 s
            print("FINISHED", time.monotonic() - start)
        except KeyboardInterrupt:
            print("INTERRUPTED %.3f" % (time.monotonic() - sent[0]))
        # The module is still usable after an abort.
        c = tubevote.centerline_mesh(*cylinder_mesh(), rmax=5)
        print("AFTER", len(c.vertices))
    """)
    assert r.returncode == 0, r.stderr
    lines = dict(line.split(" ", 1) for line in r.stdout.split("\n") if line)
    assert "INTERRUPTED" in lines, r.stdout
    # The watcher polls every 0.1 s; the abort reaches the running filter at once, and the long
    # steps (accumulation, normal smoothing) poll it between blocks of a few ms (measured: 0.08-0.2 s
    # whichever step is running).
    assert float(lines["INTERRUPTED"]) < 1.0
    assert int(lines["AFTER"]) > 0


def test_large_volume_is_not_copied():
    # A 216 MB uint8 volume (pages touched) with a small tube: the run's peak memory grows by far
    # less than the array (it is read in place); a Fortran-ordered copy of it is copied once.
    r = _run("""
        import resource
        import numpy as np
        import tubevote
        from conftest import cylinder_mask
        n = 600
        mask = np.empty((n, n, n), np.uint8)
        mask.fill(0)
        mask[100:160, 100:140, 100:140] = cylinder_mask()
        def peak():
            return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
        before = peak()
        c = tubevote.centerline(mask, maps=False)
        print("GROWTH", peak() - before, mask.nbytes, len(c.vertices))
    """)
    assert r.returncode == 0, r.stderr
    growth, size, vertices = (int(v) for v in r.stdout.split("GROWTH ")[1].split())
    assert vertices > 0
    assert growth < 0.1 * size, (growth, size)
