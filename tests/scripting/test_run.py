# SPDX-License-Identifier: MIT
"""`formwork run SCRIPT.py [ARGS]`: the embedded interpreter runs a script as `python SCRIPT.py`
would (argv, __name__, sys.path, sys.executable, exit codes, tracebacks, Ctrl-C), with this
build's formwork package and the engine's plugins, without PYTHONPATH."""
import json
import os
import pathlib
import subprocess
import sys
import textwrap

import pytest

CLI = os.environ.get("FORMWORK_CLI")
pytestmark = pytest.mark.skipif(not CLI, reason="FORMWORK_CLI is not set")


def run(tmp_path, source, *args, env=None, name="script.py"):
    script = tmp_path / name
    script.write_text(textwrap.dedent(source))
    environment = dict(os.environ)
    # The package must be found from the engine library, not from the test's environment.
    environment.pop("PYTHONPATH", None)
    environment.update(env or {})
    return subprocess.run([CLI, "run", str(script), *args], capture_output=True, text=True,
                          cwd=tmp_path, env=environment, timeout=240, check=False)


def test_argv_and_main(tmp_path):
    result = run(tmp_path, """
        import json, sys
        print(json.dumps({"argv": sys.argv, "name": __name__, "file": __file__,
                          "path0": sys.path[0]}))
        """, "-x", "--help", "plain", "--", "-", "--out=1")
    assert result.returncode == 0, result.stderr
    seen = json.loads(result.stdout)
    script = str(tmp_path / "script.py")
    assert seen["argv"] == [script, "-x", "--help", "plain", "--", "-", "--out=1"]
    assert seen["name"] == "__main__"
    assert seen["file"] == script
    assert seen["path0"] == str(tmp_path.resolve())


def test_script_folder_modules_are_importable(tmp_path):
    (tmp_path / "helper_module.py").write_text("VALUE = 41\n")
    result = run(tmp_path, "import helper_module\nprint(helper_module.VALUE + 1)\n")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "42"


def test_pythonpath_is_honoured(tmp_path):
    extra = tmp_path / "extra"
    extra.mkdir()
    (extra / "extra_module.py").write_text("NAME = 'extra'\n")
    other = tmp_path / "other"
    other.mkdir()
    result = run(other, "import extra_module\nprint(extra_module.NAME)\n", env={"PYTHONPATH": str(extra)})
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "extra"


def test_sys_exit_code(tmp_path):
    result = run(tmp_path, "import sys\nprint('before')\nsys.exit(3)\nprint('after')\n")
    assert result.returncode == 3
    assert result.stdout == "before\n"
    assert run(tmp_path, "import sys\nsys.exit()\n").returncode == 0
    message = run(tmp_path, "import sys\nsys.exit('giving up here')\n")
    assert message.returncode == 1
    assert message.stderr.strip() == "giving up here"


def test_exception_prints_traceback_and_exits_1(tmp_path):
    result = run(tmp_path, """
        def inner():
            raise ValueError("broken on purpose")

        inner()
        """)
    assert result.returncode == 1
    assert "Traceback (most recent call last)" in result.stderr
    assert "script.py\", line 3, in inner" in result.stderr
    assert result.stderr.rstrip().endswith("ValueError: broken on purpose")


def test_syntax_error_exits_1(tmp_path):
    result = run(tmp_path, "print('unclosed'\n")
    assert result.returncode == 1
    assert "SyntaxError" in result.stderr
    assert "script.py" in result.stderr


def test_missing_script_exits_2_with_one_line(tmp_path):
    missing = tmp_path / "no_such_script.py"
    result = subprocess.run([CLI, "run", str(missing), "-x"], capture_output=True, text=True, timeout=60,
                            check=False)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert str(missing) in lines[0] and "No such file" in lines[0]


def test_folder_as_script_exits_2(tmp_path):
    result = subprocess.run([CLI, "run", str(tmp_path)], capture_output=True, text=True, timeout=60, check=False)
    assert result.returncode == 2
    assert len(result.stderr.strip().splitlines()) == 1 and str(tmp_path) in result.stderr


def test_formwork_module_and_plugins(tmp_path):
    result = run(tmp_path, """
        import json, formwork
        listing = formwork.plugins()
        print(json.dumps({"energy_blocks": [b["id"] for b in listing["energy_blocks"]],
                          "failures": listing["failures"], "file": formwork.__file__}))
        """)
    assert result.returncode == 0, result.stderr
    seen = json.loads(result.stdout)
    assert seen["energy_blocks"], "no energy blocks registered"
    assert "energy.conformal" in seen["energy_blocks"]
    # The build tree's package (next to the engine library the CLI links), not another copy.
    build = pathlib.Path(CLI).resolve().parents[1]
    assert pathlib.Path(seen["file"]).resolve().is_relative_to(build)


def test_one_engine_library_in_the_process(tmp_path):
    result = run(tmp_path, """
        import formwork
        formwork.plugins()
        engines = {line.split()[-1] for line in open("/proc/self/maps") if "libformwork_engine" in line}
        print(len(engines))
        """)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "1"


def test_sys_executable_is_a_real_python(tmp_path):
    result = run(tmp_path, """
        import subprocess, sys
        print(sys.executable)
        print(subprocess.run([sys.executable, "-c", "import sys; print(sys.version_info[:2])"],
                             capture_output=True, text=True, check=True).stdout.strip())
        """)
    assert result.returncode == 0, result.stderr
    executable, version = result.stdout.splitlines()
    # The Python the build was configured with (ctest passes it), never a pyenv shim.
    configured = os.environ.get("FORMWORK_PYTHON_EXECUTABLE")
    if configured:
        assert executable == configured
    assert os.path.isabs(executable) and os.access(executable, os.X_OK)
    assert "shims" not in executable
    assert version == "(3, 11)"


def test_sigint_during_a_long_call_exits_130(tmp_path):
    result = run(tmp_path, """
        import os, signal, formwork
        sphere = formwork.icosphere(1.0, 3)
        setup = {"weights": {"conformal": 1.0, "areal": 1e-5, "position": 0.001},
                 "constraints": [{"type": "length", "name": "equator", "factor": 0.5,
                                  "path": {"plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}}}],
                 "solver": {"max_iterations": 1000}}
        calls = []

        def progress(report):
            calls.append(report["iteration"])
            if len(calls) == 2:
                os.kill(os.getpid(), signal.SIGINT)
            return True

        formwork.deform(sphere, setup, progress)
        print("not interrupted after", len(calls), "steps")
        """)
    assert result.returncode == 130, (result.returncode, result.stdout, result.stderr)
    assert "KeyboardInterrupt" in result.stderr
    assert "not interrupted" not in result.stdout


def test_help_documents_the_command():
    result = subprocess.run([CLI, "run", "--help"], capture_output=True, text=True, timeout=60, check=False)
    assert result.returncode == 0
    for text in ("SCRIPT", "sys.argv", "130", "sys.exit"):
        assert text in result.stdout
    listed = subprocess.run([CLI, "--help"], capture_output=True, text=True, timeout=60, check=False).stdout
    assert "run" in listed.split()


def test_run_without_a_script_is_a_usage_error():
    result = subprocess.run([CLI, "run"], capture_output=True, text=True, timeout=60, check=False)
    assert result.returncode == 2
    assert "script" in result.stderr.lower()
