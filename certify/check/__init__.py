"""The checker: replays certificates with no code of the producer (see :mod:`certify.check.verify`).

Importing this package loads only ``certify.check`` and ``certify.model`` (the specification both
sides share), the standard library, python-flint (exact field arithmetic of the model) and mpmath
(interval cos/sin), never numpy: ``tests/test_architecture.py`` asserts it.
"""

from .errors import CheckFailure
from .verify import VerifyResult, verify_content, verify_file, verify_paths

__all__ = ["CheckFailure", "VerifyResult", "verify_content", "verify_file", "verify_paths"]
