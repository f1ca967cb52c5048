"""The one way a check fails: :class:`CheckFailure`, whose message names the claim and the datum."""

__all__ = ["CheckFailure", "expect", "fail"]


class CheckFailure(Exception):
    """A certificate that does not replay; the one-line message names the claim and the datum."""


def fail(message):
    raise CheckFailure(message)


def expect(condition, message):
    """Raise CheckFailure(message) unless condition is exactly True."""
    if condition is not True:
        raise CheckFailure(message)
