# SPDX-License-Identifier: MIT
"""Ctrl-C during long calls: the solve stops at the next iteration, KeyboardInterrupt is raised
once the engine has returned, and the process stays usable (the next call works)."""
import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import formwork


@pytest.fixture(autouse=True)
def python_sigint_handler():
    """Python's own SIGINT handler, as in an interactive session, whatever the test runner set
    (a runner started with SIGINT ignored would hand that on)."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def length_terms(sphere, factor):
    path = formwork.plane_section(sphere, [0, 0, 0], [0, 0, 1])
    # With the areal term the solve takes many steps (conformal and length alone: one scaling).
    return [formwork.make_energy("energy.conformal"), formwork.make_energy("energy.areal"),
            (formwork.make_energy("energy.length"), {"path": path, "factor": factor})]


def equator_setup(factor):
    return {"weights": {"conformal": 1.0, "areal": 1e-5},
            "constraints": [{"type": "length", "factor": factor,
                             "path": {"plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}}}]}


def interrupt_at(iteration, seen):
    def progress(report):
        seen.append(report["iteration"])
        if report["iteration"] == iteration:
            os.kill(os.getpid(), signal.SIGINT)
    return progress


def test_sigint_during_minimize_raises_keyboard_interrupt_and_the_next_call_works():
    sphere = formwork.icosphere(1.0, 2)
    seen = []
    with pytest.raises(KeyboardInterrupt):
        formwork.minimize(sphere, length_terms(sphere, 0.5), progress=interrupt_at(1, seen))
    # The solve stopped there: no iteration after the interrupted one was reported.
    assert seen == [0, 1]
    _, report = formwork.minimize(sphere, length_terms(sphere, 0.9), options=formwork.SolverOptions(max_iterations=3))
    assert report["iterations"] == 3


def test_sigint_during_deform_raises_keyboard_interrupt_and_the_next_call_works():
    sphere = formwork.icosphere(1.0, 2)
    seen = []
    with pytest.raises(KeyboardInterrupt):
        formwork.deform(sphere, equator_setup(0.5), progress=interrupt_at(2, seen))
    assert seen == [0, 1, 2]
    deformed, report = formwork.deform(sphere, equator_setup(0.9))
    assert report["constraints"][0]["relative_error"] < 0.02


def test_sigint_during_process_curvature_raises_keyboard_interrupt():
    sphere = formwork.icosphere(1.0, 2)
    seen = []
    filters = {"filters": [{"type": "scale", "kappa1": 0.5, "kappa2": 0.5}]}
    with pytest.raises(KeyboardInterrupt):
        formwork.process_curvature(sphere, filters, progress=interrupt_at(1, seen))
    assert seen == [0, 1]


def test_sigint_during_deform_image_raises_keyboard_interrupt():
    ys, xs = np.mgrid[0:150, 0:200]
    photo = np.stack([xs * 255 // 200, ys * 255 // 150, xs * 0 + 128], axis=2).astype(np.uint8)
    constraints = {"mesh": {"max_edge_px": 10},
                   "constraints": [{"type": "area", "polygon": [[50, 50], [100, 50], [100, 100], [50, 100]],
                                    "factor": 2.0}]}
    seen = []
    with pytest.raises(KeyboardInterrupt):
        formwork.deform_image(photo, constraints, progress=interrupt_at(1, seen))
    assert seen == [0, 1]
    assert formwork.deform_image(photo, constraints).report["constraints"][0]["relative_error"] < 0.01


# A child process so the real signal path is exercised: the parent sends SIGINT while the child
# is inside the engine's solve (no Python callback runs unless one is given); the solve must stop
# and KeyboardInterrupt reach the script. The solve would otherwise run until max_iterations.
CHILD = textwrap.dedent("""
    import signal
    import sys
    import formwork
    signal.signal(signal.SIGINT, signal.default_int_handler)
    sphere = formwork.icosphere(1.0, 4)
    path = formwork.plane_section(sphere, [0, 0, 0], [0, 0, 1])
    terms = [formwork.make_energy("energy.conformal"), formwork.make_energy("energy.areal"),
             (formwork.make_energy("energy.length"), {"path": path, "factor": 0.3})]
    endless = formwork.SolverOptions(max_iterations=100000, gradient_tolerance=0, step_tolerance=0,
                                     function_tolerance=0, num_threads=1)
    seen = []
    def progress(report):
        seen.append(report["iteration"])
        if len(seen) == 1:
            print("solving", flush=True)
    with_callback = sys.argv[1] == "callback"
    try:
        if not with_callback:
            print("solving", flush=True)
        formwork.minimize(sphere, terms, options=endless, progress=progress if with_callback else None)
        print("finished")
    except KeyboardInterrupt:
        print("interrupted")
    _, report = formwork.minimize(sphere, terms, options=formwork.SolverOptions(max_iterations=1))
    print("second call", report["iterations"])
""")


@pytest.mark.parametrize("mode", ["callback", "no-callback"])
def test_ctrl_c_stops_a_long_solve_in_a_child_process(mode):
    child = subprocess.Popen([sys.executable, "-c", CHILD, mode], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    try:
        assert child.stdout.readline().strip() == "solving"
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=120)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == 0, err
    assert out.split("\n")[:2] == ["interrupted", "second call 1"], out + err
