"""Hooks of the Ctrl-C tests (test_faults.py), run by Python's start-up in their children.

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

Each event is one line on the file descriptor ``PIPEROBOT_TEST_FD`` (a pipe
the test reads). Only modules Python has loaded before this one are used,
so the start-up imports what it would without the hook. The variables are
removed, so that children of the child are not hooked.
"""

import _signal  # as the package does: `signal` would load enum at start-up
import os
import sys

_AT = os.environ.pop("PIPEROBOT_TEST_SIGINT_AT", "")
_HOLD = os.environ.pop("PIPEROBOT_TEST_HOLD", "")
_FD = int(os.environ.pop("PIPEROBOT_TEST_FD", "-1"))


def _say(event):
    os.write(_FD, f"{event}\n".encode())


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


if _AT:
    sys.meta_path.insert(0, _SigintAt)
if _HOLD:
    sys.meta_path.insert(0, _Hold)
