"""The one harness of the Python-driven tests (tests/**/test_*.py): named checks,
a closing line 'N passed, M failed' and exit status 1 if any check failed."""
import sys

_passed = []
_failed = []


def check(ok, what, detail=""):
    """Records a check: ok is its outcome, what says what it checks."""
    ok = bool(ok)
    print("%-4s %s%s" % ("ok" if ok else "FAIL", what, (" " + detail) if detail else ""), flush=True)
    (_passed if ok else _failed).append(what)
    return ok


def check_close(what, measured, expected, rel_tol):
    """|measured - expected| <= rel_tol |expected|."""
    err = abs(measured - expected) / abs(expected)
    return check(err <= rel_tol, what, "measured %-13.6g expected %-13.6g rel. error %.2e (tol %.1e)"
                 % (measured, expected, err, rel_tol))


def check_within(what, measured, expected, abs_tol):
    """|measured - expected| <= abs_tol."""
    return check(abs(measured - expected) <= abs_tol, what, "measured %.4f, expected %.4f, tol %.4g"
                 % (measured, expected, abs_tol))


def fail(msg):
    """A failure that ends the test at once (a run that did not complete, ...)."""
    _failed.append(msg)
    print("FAIL " + msg, flush=True)
    finish()


def failures():
    return list(_failed)


def finish():
    """Prints the closing line and exits: 1 if any check failed, else 0."""
    if _failed:
        print("failed: " + "; ".join(_failed))
    print("%d passed, %d failed" % (len(_passed), len(_failed)))
    sys.exit(1 if _failed else 0)
