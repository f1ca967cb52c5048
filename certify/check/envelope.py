"""The envelope of a certificate file: bounded size and nesting, JSON, schema, content hash.

A certificate file is ``{"certificate": content, "content_sha256": hex, "run": {...}}``; only
``content`` is hashed (SHA-256 of its canonical JSON, :mod:`certify.model.canonical`), ``run``
(dates, timings) is informational and never read.  Limits, each a one-line
:class:`certify.check.errors.CheckFailure`: at most :data:`MAX_FILE_BYTES` bytes (checked before
the file is read) and JSON nesting at most :data:`MAX_DEPTH`.
"""

import json
from pathlib import Path

from ..model.canonical import content_hash
from .errors import CheckFailure

__all__ = ["SCHEMA", "MAX_FILE_BYTES", "MAX_DEPTH", "depth_ok", "read_envelope", "read_document"]

SCHEMA = "certify-certificate/1"
MAX_FILE_BYTES = 256 << 20   # 256 MiB (the archive's largest file is 0.4 MB)
MAX_DEPTH = 40               # JSON nesting (genuine certificates nest 12 deep)


def depth_ok(doc):
    """True if no value of doc is nested deeper than MAX_DEPTH (level by level: no recursion, each
    container visited once).  doc is what :func:`json.loads` returns: its containers are exactly of type
    dict or list (so an exact type test finds every one)."""
    level, depth = [doc], 1
    while level:
        if depth > MAX_DEPTH:
            return False
        nested = []
        for value in level:
            items = value.values() if type(value) is dict else value
            nested += [x for x in items if type(x) is dict or type(x) is list]
        level, depth = nested, depth + 1
    return True


def read_envelope(path):
    """The parsed document of a certificate file whose envelope is intact; raises CheckFailure."""
    return read_document(path, SCHEMA)


def read_document(path, schema):
    """The parsed document ``{"certificate": content, "content_sha256": ...}`` of a file of bounded size
    and nesting whose content has the given ``schema`` and whose hash matches; raises CheckFailure
    (the one reader of both kinds of certificate: valences, and the threshold of
    :mod:`certify.check.replay_threshold`)."""
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise CheckFailure(f"file of {size} bytes exceeds the limit of {MAX_FILE_BYTES} bytes")
        with path.open("rb") as fh:
            raw = fh.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise CheckFailure(f"cannot read ({exc.strerror or exc})") from None
    if len(raw) > MAX_FILE_BYTES:
        raise CheckFailure(f"file exceeds the limit of {MAX_FILE_BYTES} bytes")
    try:
        doc = json.loads(raw.decode("utf-8"))
    except RecursionError:
        raise CheckFailure(f"JSON nested deeper than the limit {MAX_DEPTH}") from None
    except (ValueError, UnicodeDecodeError) as exc:   # JSONDecodeError, or an integer of too many digits
        raise CheckFailure(f"not a JSON file (truncated or corrupted): {str(exc)[:120]}") from None
    if isinstance(doc, (dict, list)) and not depth_ok(doc):
        raise CheckFailure(f"JSON nested deeper than the limit {MAX_DEPTH}")
    if not isinstance(doc, dict) or not isinstance(doc.get("certificate"), dict):
        raise CheckFailure("not a certify certificate (no 'certificate' object)")
    content = doc["certificate"]
    if content.get("schema") != schema:
        raise CheckFailure(f"unknown schema {str(content.get('schema'))[:60]!r} (expected {schema})")
    if doc.get("content_sha256") != content_hash(content):
        raise CheckFailure("content_sha256 does not match the content (the file was edited or corrupted)")
    return doc
