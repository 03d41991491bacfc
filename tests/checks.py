"""The pass/fail bookkeeping the Python test scripts share: check() prints one line per assertion and
records it; finish() prints the tally and exits 1 if any check failed."""
import sys

failures, passed = [], []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    (passed if cond else failures).append(what)


def finish(label):
    print(f"{label}: {len(passed)} passed, {len(failures)} failed")
    sys.exit(1 if failures else 0)
