"""runtools.py: atomic output files and clean interrupts for the pipeline scripts (stdlib only).

  atomic_write(path, text)     write text to a temp file next to path, then rename it over path:
                               readers see the old or the new file, never a partial one
  atomic_open(path)            the same as a context manager (with atomic_open(p) as f: f.write(..))
  on_signals(cleanup=None)     SIGINT / SIGTERM -> kill the registered child processes, remove the
                               registered temp files, run cleanup, print ONE line and exit 130 / 143
                               (no traceback). Under run_all.sh (DT2_SIGNAL_QUIET=1) the line is
                               left to run_all.sh, which prints its own.
  track(proc) / untrack(proc)  child processes to kill on a signal
"""
import contextlib
import os
import signal
import sys
import threading

_lock = threading.Lock()
_procs = set()
_temps = set()
_cleanup = []


def _tmp_name(path):
    d, b = os.path.split(path)
    return os.path.join(d, ".%s.tmp.%d.%d" % (b, os.getpid(), threading.get_ident() % 100000))


@contextlib.contextmanager
def atomic_open(path, mode="w"):
    """Open a temp file beside path; on a clean exit fsync-free rename over path, else remove it."""
    tmp = _tmp_name(path)
    with _lock:
        _temps.add(tmp)
    ok = False
    try:
        with open(tmp, mode, newline="" if "b" not in mode else None) as f:
            yield f
        os.replace(tmp, path)
        ok = True
    finally:
        with _lock:
            _temps.discard(tmp)
        if not ok:
            with contextlib.suppress(OSError):
                os.remove(tmp)


def atomic_write(path, text):
    with atomic_open(path) as f:
        f.write(text)


def track(proc):
    with _lock:
        _procs.add(proc)


def untrack(proc):
    with _lock:
        _procs.discard(proc)


def add_cleanup(fn):
    _cleanup.append(fn)


def _handler(signum, frame):
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    with _lock:
        procs, temps = list(_procs), list(_temps)
    for p in procs:
        with contextlib.suppress(Exception):
            p.kill()
    for p in procs:
        with contextlib.suppress(Exception):
            p.wait(timeout=5)
    for t in temps:
        with contextlib.suppress(OSError):
            os.remove(t)
    for fn in _cleanup:
        with contextlib.suppress(Exception):
            fn()
    name = "SIGINT" if signum == signal.SIGINT else "SIGTERM"
    if os.environ.get("DT2_SIGNAL_QUIET") != "1":
        sys.stderr.write("%s: interrupted by %s; earlier results left as they were\n"
                         % (os.path.basename(sys.argv[0]), name))
    sys.stderr.flush()
    # os._exit: worker threads still blocked in subprocess calls must not be joined
    os._exit(128 + signum)


def on_signals(cleanup=None):
    if cleanup:
        add_cleanup(cleanup)
    signal.signal(signal.SIGINT, _handler)
    signal.signal(signal.SIGTERM, _handler)
