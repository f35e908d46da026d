"""Ctrl-C inside a compiled loop ends the process at once, with nothing written.

A numba loop does not return to the interpreter until it is done, so Python's SIGINT
handler, which raises KeyboardInterrupt between bytecodes, would wait for the end of the
run (minutes to days; Ctrl-C seemed ignored, and the rigid loop was seen to crash after
it). Inside `compiled_loop()` SIGINT takes its default action instead: the kernel ends the
process, the shell reports exit status 130 (128 + SIGINT) and Snakemake a failed job. The
loops write nothing to disk (run files and checkpoints are written after they return,
under temporary names), so nothing finished is lost and nothing partial is left.
Outside the loops Ctrl-C raises KeyboardInterrupt as usual (the CLI then exits 130).
"""

import contextlib
import signal
import threading


@contextlib.contextmanager
def compiled_loop():
    """SIGINT's default action while the block runs (only where Python's own handler is
    installed: main thread, not an ignored or custom handler)."""
    if (threading.current_thread() is not threading.main_thread()
            or signal.getsignal(signal.SIGINT) is not signal.default_int_handler):
        yield
        return
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, signal.default_int_handler)
