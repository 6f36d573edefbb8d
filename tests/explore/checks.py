"""A test script's named checks: check() prints "ok" or "FAILED" with the check's name and counts
it; summary() prints the counts and returns the script's exit code (1 if any check failed)."""

passed, failed = 0, 0


def check(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
        print(f"ok      {name}", flush=True)
    else:
        failed += 1
        print(f"FAILED  {name} {detail}", flush=True)


def summary():
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1
