"""Hooks of the tests that stop a child at a known point, run by Python's start-up in it.

A child started with this folder first on ``PYTHONPATH`` loads this module
before its own code. It does nothing unless one of these is set:

``PIPEROBOT_TEST_SIGINT_AT=module``
    The child sends itself SIGINT as the import of ``module`` begins (the
    first time it is imported), so the signal lands at a known point of the
    start-up and not at a moment a sleep guessed.
``PIPEROBOT_TEST_HOLD=module:function``
    ``module.function``, when called, says ``ready`` and then waits for its
    stdin to close before it runs: the test signals a child that is known to
    be inside that work, which cannot have finished before the signal came.
``PIPEROBOT_TEST_HOLD_REPLACE=name``
    ``os.replace`` onto a file of that name says ``ready`` and never returns:
    the test kills a job known to be in the middle of writing that file.

Each event is one line on the file descriptor ``PIPEROBOT_TEST_FD`` (a pipe
the test reads), or appended to the file ``PIPEROBOT_TEST_REPORT`` (a FIFO
the test reads, for a child that does not inherit the test's descriptors).
Only modules Python has loaded before this one are used, so the start-up
imports what it would without the hook. The variables are removed, so that
children of the child are not hooked.
"""

import _signal  # as the package does: `signal` would load enum at start-up
import os
import sys

_AT = os.environ.pop("PIPEROBOT_TEST_SIGINT_AT", "")
_HOLD = os.environ.pop("PIPEROBOT_TEST_HOLD", "")
_HOLD_REPLACE = os.environ.pop("PIPEROBOT_TEST_HOLD_REPLACE", "")
_FD = int(os.environ.pop("PIPEROBOT_TEST_FD", "-1"))
_REPORT = os.environ.pop("PIPEROBOT_TEST_REPORT", "")


def _say(event):
    line = f"{event}\n".encode()
    if not _REPORT:
        os.write(_FD, line)
        return
    fd = os.open(_REPORT, os.O_WRONLY | os.O_APPEND)
    try:
        os.write(fd, line)
    finally:
        os.close(fd)


class _SigintAt:
    """Send SIGINT to this process as the import of ``_AT`` begins."""

    @staticmethod
    def find_spec(name, path=None, target=None):
        if name != _AT:
            return None
        sys.meta_path.remove(_SigintAt)
        _say(f"sigint at {name}")
        os.kill(os.getpid(), _signal.SIGINT)  # handled before this call returns
        return None


class _Hold:
    """Wrap ``function`` of ``module`` as the module loads: say ready, wait on stdin, run."""

    @staticmethod
    def find_spec(name, path=None, target=None):
        module, function = _HOLD.split(":")
        if name != module:
            return None
        sys.meta_path.remove(_Hold)
        import importlib.util

        spec = importlib.util.find_spec(name)
        run_module = spec.loader.exec_module

        def exec_module(loaded):
            run_module(loaded)
            work = getattr(loaded, function)

            def held(*args, **kwargs):
                _say(f"ready in {name}.{function}")
                # a signal that comes before the read starts is handled when
                # it returns (at stdin's end), one during it ends the read
                os.read(0, 1)
                return work(*args, **kwargs)

            setattr(loaded, function, held)

        spec.loader.exec_module = exec_module
        return spec


_replace = os.replace


def _held_replace(src, dst, **kwargs):
    if os.path.basename(dst) == _HOLD_REPLACE:
        _say(f"ready to replace {_HOLD_REPLACE}")
        os.read(os.pipe()[0], 1)  # never returns: nothing writes to this pipe
    return _replace(src, dst, **kwargs)


if _HOLD_REPLACE:
    os.replace = _held_replace
if _AT:
    sys.meta_path.insert(0, _SigintAt)
if _HOLD:
    sys.meta_path.insert(0, _Hold)
