"""Certificates: one JSON document per scheme and valence (schema ``certify-certificate/1``).

Layout (see the README for every field)::

    {"certificate": {...hashed content...},
     "content_sha256": "<SHA-256 of the canonical JSON of 'certificate'>",
     "run": {...timings and dates, not hashed...}}

The hashed content is a pure function of the scheme definition, N and the options,
so the same input gives the same bytes.  Canonical JSON: sorted keys, separators
(",", ":"), ASCII.  Files are written atomically (temporary file in the same folder,
fsync, rename), so an interrupted run never leaves a partial certificate.
"""

import json
import os
import tempfile
import time
from pathlib import Path

from . import __version__
from .blocks import fourier_blocks
from .conditions import reality_claim, symmetry_claim, table3
from .encode import canonical_json, content_hash, exact, text_hash
from .regularity import check_regularity
from .spectrum import analyse_spectrum

__all__ = ["SCHEMA", "build_certificate", "certified_from", "certificate_text", "write_atomic_text",
           "certificate_path", "read_certificate", "CertificateError"]

SCHEMA = "certify-certificate/1"


class CertificateError(ValueError):
    """An unreadable or inconsistent certificate file (one-line message)."""


def _encode_value(v):
    if isinstance(v, dict):
        return {str(k): _encode_value(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_encode_value(x) for x in v]
    if isinstance(v, (bool, int, str)) or v is None:
        return v
    return exact(v)


def _claim_json(claim):
    return {"name": claim.name, "checks": claim.checks, "method": claim.method,
            "result": claim.result, "reason": claim.reason, "values": _encode_value(claim.values)}


def certified_from(results):
    """(C1, certified) from claim results by name: what the summary may say (README).

    C1 = convergence, the C1 spectrum and a regular characteristic map; certified (= bounded
    curvature) = C1 and the bounded-curvature spectrum.  Only results that are exactly True count.
    """
    c1 = all(results[name] is True for name in ("convergence", "c1_spectrum", "regularity"))
    return c1, c1 and results["bounded_curvature_spectrum"] is True


def build_certificate(scheme, N, max_depth=10):
    """Prove what can be proven for the scheme at valence N; returns (content, seconds per stage)."""
    timings = {}
    t0 = time.perf_counter()
    weights = scheme.weights(N)
    blocks = fourier_blocks(weights)
    timings["model"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    conditions = table3(weights)
    symmetry, real = symmetry_claim(weights), reality_claim(weights)
    timings["table3"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    spectrum = analyse_spectrum(weights, blocks, condition4=conditions[3])
    timings["spectrum"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    regularity = check_regularity(weights, blocks[1], max_depth=max_depth)
    timings["regularity"] = time.perf_counter() - t0

    claims = [_claim_json(c) for c in conditions + [symmetry, real]]
    claims += [_claim_json(c) for c in spectrum.claims]
    claims += [_claim_json(c) for c in regularity.claims]
    s, r = spectrum.summary, regularity.summary
    c1, certified = certified_from({c.name: c.result for c in spectrum.claims + regularity.claims})
    summary = {
        "scheme": scheme.name,
        "N": N,
        "conditions": {c.name: c.result is True for c in conditions},
        "symmetry": symmetry.result is True,
        "convergence": s["convergence"],
        "c1_spectrum": s["c1_spectrum"],
        "bounded_curvature_spectrum": s["bounded_curvature_spectrum"],
        "subdominant": s["subdominant"],
        "subdominant_multiplicity": s["subdominant_multiplicity"],
        "eta_multiplicity": s["eta_multiplicity"],
        "max_other_modulus": s["max_other_modulus"],
        "regularity": {k: r[k] for k in ("max_depth", "leaves", "checks", "certified")},
        "c1": c1,
        "bounded_curvature": certified,
        "certified": certified,
        "reason": "; ".join(x for x in (s.get("reason", ""), r.get("reason", "")) if x),
    }
    content = {
        "schema": SCHEMA,
        "tool": {"name": "certify", "version": __version__},
        "scheme": {"name": scheme.name, "title": scheme.title, "reference": scheme.reference,
                   "sha256": scheme.sha256(), "definition": scheme.data},
        "N": N,
        "options": {"max_depth": max_depth},
        "field": {"M": weights.field.M},
        "weights": {"alpha": [exact(w) for w in weights.values["alpha"]],
                    "beta": [exact(w) for w in weights.values["beta"]],
                    "gamma": [exact(w) for w in weights.values["gamma"]],
                    "reconstructed": list(weights.reconstructed)},
        "claims": claims,
        "spectrum": spectrum.data,
        "regularity": regularity.data,
        "summary": summary,
    }
    return content, timings


def certificate_path(out_dir, scheme_name, N):
    return Path(out_dir) / scheme_name / f"N{N:03d}.json"


def write_atomic_text(path, text):
    """Write text to path atomically: a crash leaves either the old file or the new one."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; give the file ordinary permissions
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def certificate_text(content, timings):
    """The certificate file: {"certificate": content, "content_sha256": ..., "run": ...} as compact,
    key-sorted JSON, whose "certificate" part is exactly the canonical text that is hashed."""
    canonical = canonical_json(content)
    run = {"date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
           "seconds": {k: round(v, 4) for k, v in timings.items()}}
    return f'{{"certificate":{canonical},"content_sha256":"{text_hash(canonical)}","run":{canonical_json(run)}}}\n'


def read_certificate(path):
    """Load a certificate file and check its envelope and content hash; raises CertificateError."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise CertificateError(f"{path}: cannot read ({exc.strerror or exc})") from None
    try:
        doc = json.loads(raw.decode("utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise CertificateError(f"{path}: not a JSON file (truncated or corrupted): {exc}") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("certificate"), dict):
        raise CertificateError(f"{path}: not a certify certificate (no 'certificate' object)")
    content = doc["certificate"]
    if content.get("schema") != SCHEMA:
        raise CertificateError(f"{path}: unknown schema {content.get('schema')!r} (expected {SCHEMA})")
    if doc.get("content_sha256") != content_hash(content):
        raise CertificateError(f"{path}: content_sha256 does not match the content (the file was edited or corrupted)")
    return doc
