"""runtools.py: atomic output files and clean interrupts for the pipeline scripts (stdlib only).

  atomic_write(path, text)     write text to a temp file next to path, then rename it over path:
                               readers see the old or the new file, never a partial one
  atomic_open(path)            the same as a context manager (with atomic_open(p) as f: f.write(..))
  on_signals(cleanup=None)     SIGINT / SIGTERM -> kill the registered child processes, remove the
                               registered temp files, run cleanup, print ONE line and exit 130 / 143
                               (no traceback). Under run_all.sh (DT2_SIGNAL_QUIET=1) the line is
                               left to run_all.sh, which prints its own.
  spawn(cmd, **popen_kw)       subprocess.Popen, tracked, and refused (None) once a signal is being
                               handled: a worker thread cannot start a child the handler misses
                               (such a child would inherit the handler's SIG_IGN and outlive the run)
  track(proc) / untrack(proc)  child processes to kill on a signal
"""
import contextlib
import os
import signal
import subprocess
import sys
import threading

# re-entrant: the signal handler runs in the main thread, which may hold the lock (atomic_open)
_lock = threading.RLock()
_stopping = False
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


def spawn(cmd, **kw):
    """Popen(cmd, **kw), tracked; None once a signal is being handled. The lock is held across the
    fork, so the handler either sees the child (and kills it) or the child is never started."""
    with _lock:
        if _stopping:
            return None
        p = subprocess.Popen(cmd, **kw)
        _procs.add(p)
        return p


def track(proc):
    with _lock:
        _procs.add(proc)


def untrack(proc):
    with _lock:
        _procs.discard(proc)


def add_cleanup(fn):
    _cleanup.append(fn)


def _handler(signum, frame):
    global _stopping
    with _lock:   # from here on spawn() starts nothing; then ignore further signals
        _stopping = True
        procs, temps = list(_procs), list(_temps)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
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
