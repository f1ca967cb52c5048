"""The canonical form of a certificate's content (part of the specification both sides share).

Canonical JSON = sorted keys, separators ``,`` and ``:``, ASCII; the content hash is the
SHA-256 of that text.  A certificate produced twice is byte-identical in its content.

>>> canonical_json({"b": [1, 2], "a": "x"})
'{"a":"x","b":[1,2]}'
>>> content_hash({}) == text_hash("{}")
True
"""

import hashlib
import json

__all__ = ["canonical_json", "content_hash", "text_hash"]


def canonical_json(obj):
    """Canonical JSON: sorted keys, no whitespace, ASCII (the form that is hashed)."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=True)


def text_hash(text):
    """SHA-256 (hex) of a text's ASCII/UTF-8 bytes."""
    return hashlib.sha256(text.encode()).hexdigest()


def content_hash(obj):
    """SHA-256 (hex) of the canonical JSON of obj."""
    return text_hash(canonical_json(obj))
