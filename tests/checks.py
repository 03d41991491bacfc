"""The pass/fail bookkeeping the pytest tests that drive the binary share: check() prints one line per
assertion and records it, so that one run reports every failed assertion; finish() prints the tally and
fails the test if any check failed."""

failures, passed = [], []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    (passed if cond else failures).append(what)


def finish(label):
    print(f"{label}: {len(passed)} passed, {len(failures)} failed")
    failed = list(failures)
    failures.clear()
    passed.clear()
    assert not failed, f"{label}: failed: " + "; ".join(failed)
