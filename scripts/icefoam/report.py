"""Validation pages written by the scripts that measure them: a script replaces its own
section of a docs/validation page (between the markers '<!-- NAME results: begin -->'
and '<!-- NAME results: end -->') with its tables, under a line that says what ran, at
which commit, on which machine and when."""
import datetime
import os
import platform
import shlex
import subprocess
import sys

from . import paths


def commit():
    """The repository's commit (with '+changes' if tracked files differ from it), or 'unknown'."""
    def git(*args):
        p = subprocess.run(["git", "-C", paths.ROOT] + list(args), capture_output=True, text=True)
        return p.stdout.strip() if p.returncode == 0 else ""
    head = git("rev-parse", "--short=12", "HEAD")
    return (head + ("+changes" if git("status", "--porcelain", "--untracked-files=no") else "")) if head else "unknown"


def machine():
    """The CPU model, cores and memory of this machine, in words."""
    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            model = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    memory = ""
    try:
        with open("/proc/meminfo") as f:
            kib = int(next(line.split()[1] for line in f if line.startswith("MemTotal")))
        memory = ", %.0f GiB" % (kib / 2 ** 20)
    except (OSError, StopIteration):
        pass
    return "%s, %d cores%s, %s" % (model, os.cpu_count() or 0, memory, platform.platform(terse=True))


def provenance():
    """'Written by `command` at commit X on MACHINE, DATE.' for the running script."""
    command = " ".join([os.path.relpath(os.path.abspath(sys.argv[0]), paths.ROOT)] + [shlex.quote(a) for a in sys.argv[1:]])
    return "Written by `%s` at commit %s on %s, %s." % (command, commit(), machine(),
                                                        datetime.datetime.now().strftime("%Y-%m-%d %H:%M"))


def write_section(page, name, text):
    """Puts provenance() and text between the page's markers for name (the whole file if
    it has none)."""
    begin, end = "<!-- %s results: begin -->" % name, "<!-- %s results: end -->" % name
    body = "%s\n\n%s\n\n%s\n" % (begin, provenance(), text.strip())
    old = open(page).read() if os.path.exists(page) else ""
    if begin in old and end in old:
        new = old[:old.index(begin)] + body + old[old.index(end):]
    else:
        new = body + end + "\n"
    with open(page, "w") as f:
        f.write(new)
