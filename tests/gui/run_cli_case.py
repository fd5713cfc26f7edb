#!/usr/bin/python3.11
# SPDX-License-Identifier: MIT
# Runs one command-line case of formwork-gui and checks how it ends: the exit code (a clean
# non-zero exit, not a crash), that stderr is a single line naming the problem, what stdout
# says, and that no output file was left behind. Standard library only.
#
# usage: run_cli_case.py [--exit-code N | --nonzero] [--stderr-one-line]
#                        [--stderr-contains S]... [--stdout-contains S]... [--absent FILE]...
#                        -- COMMAND [ARG...]
import argparse
import os
import subprocess
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    expect = parser.add_mutually_exclusive_group(required=True)
    expect.add_argument("--exit-code", type=int)
    expect.add_argument("--nonzero", action="store_true",
                        help="any exit code from 1 to 125 (a crash or a signal fails)")
    parser.add_argument("--stderr-one-line", action="store_true")
    parser.add_argument("--stderr-contains", action="append", default=[])
    parser.add_argument("--stdout-contains", action="append", default=[])
    parser.add_argument("--absent", action="append", default=[],
                        help="a file that must not exist afterwards (removed before the run)")
    parser.add_argument("--timeout", type=float, default=60.0)
    parser.add_argument("command", nargs=argparse.REMAINDER)
    args = parser.parse_args()
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        parser.error("no command given")

    for path in args.absent:
        if os.path.exists(path):
            os.remove(path)
    try:
        result = subprocess.run(command, capture_output=True, text=True, timeout=args.timeout)
    except subprocess.TimeoutExpired:
        print(f"timed out after {args.timeout} s: {' '.join(command)}", file=sys.stderr)
        return 1

    failures = []
    code = result.returncode
    if args.nonzero:
        # Negative: killed by a signal (segfault, abort); 126+: could not run, or a shell's
        # report of a signal.
        if not 1 <= code <= 125:
            failures.append(f"exit code {code}, expected a clean failure (1 to 125)")
    elif code != args.exit_code:
        failures.append(f"exit code {code}, expected {args.exit_code}")
    stderr_lines = [line for line in result.stderr.splitlines() if line.strip()]
    if args.stderr_one_line and len(stderr_lines) != 1:
        failures.append(f"stderr has {len(stderr_lines)} lines, expected exactly one")
    for text in args.stderr_contains:
        if text not in result.stderr:
            failures.append(f"stderr does not contain {text!r}")
    for text in args.stdout_contains:
        if text not in result.stdout:
            failures.append(f"stdout does not contain {text!r}")
    for path in args.absent:
        if os.path.exists(path):
            failures.append(f"{path} exists but should not")

    print(f"$ {' '.join(command)}\nexit code {code}\nstdout: {result.stdout!r}\n"
          f"stderr: {result.stderr!r}")
    for failure in failures:
        print(f"FAIL: {failure}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
