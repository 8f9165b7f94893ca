"""How many examples a property test draws: all in the whole suite, a quarter in the quick loop.

Hypothesis's own advice is a profile per setting (fewer examples while one
works, more in CI); here the number is each test's own, so it is scaled
instead. tests/conftest.py sets :data:`quick` when the run leaves out the
``sweep`` mark, as the quick loop of docs/development.md does.
"""

#: Whether this run is the quick loop.
quick = False
#: The share of the examples the quick loop draws.
QUICK_SHARE = 4


def examples(count: int) -> int:
    """``count`` in the whole suite; a quarter of it, at least ten, in the quick loop."""
    return max(10, count // QUICK_SHARE) if quick else count
