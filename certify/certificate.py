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

import os
import tempfile
import time
from pathlib import Path

from . import __version__
from .check.decisions import properties, regularity_skipped, regularity_verdict, summary_reason
from .check.envelope import SCHEMA
from .conditions import Claim, reality_claim, symmetry_claim, table3
from .encode import exact
from .model.blocks import fourier_blocks
from .model.canonical import canonical_json, text_hash
from .jacobian import check_jacobian, skipped_jacobian
from .regularity import DEFAULT_MAX_NETS, check_regularity, skipped_regularity
from .spectrum import analyse_spectrum

__all__ = ["build_certificate", "certificate_text", "write_atomic_text", "write_atomic_bytes", "certificate_path"]


_PLAIN = (bool, int, str, type(None))


class _Exact:
    """:func:`certify.encode.exact`, each distinct irrational value encoded once per certificate (mirror
    weights and the values of the claims recur); a new dict per call.  Key: the field and the reduced
    polynomial's integer coefficients, so equal keys are the same representation, encoded alike."""

    def __init__(self):
        self.memo = {}

    def __call__(self, x):
        if not hasattr(x, "field") or x.is_rational():
            return exact(x)
        key = (x.field.M, x.integer_coefficients())
        out = self.memo.get(key)
        if out is None:
            out = self.memo[key] = exact(x)
        return dict(out)


def _encode_value(v, enc=exact):
    """A claim's values as JSON data: mappings with string keys, lists, plain scalars, and every other
    number exactly (``enc``, :func:`certify.encode.exact` or an :class:`_Exact`)."""
    t = type(v)
    if t is str or t is int or t is bool or v is None:      # the common cases first (exact types)
        return v
    if t is dict or isinstance(v, dict):
        return {str(k): _encode_value(x, enc) for k, x in v.items()}
    if t is list or t is tuple or isinstance(v, (list, tuple)):
        return [_encode_value(x, enc) for x in v]
    if isinstance(v, _PLAIN):
        return v
    return enc(v)


def _claim_json(claim, enc=exact):
    return {"name": claim.name, "checks": claim.checks, "method": claim.method,
            "result": claim.result, "reason": claim.reason, "values": _encode_value(claim.values, enc)}


def build_certificate(scheme, N, max_depth=10, max_nets=DEFAULT_MAX_NETS):
    """Prove what can be proven for the scheme at valence N; returns (content, seconds per stage).

    Options (recorded in ``options``): ``max_depth``, the depth cap of Condition 5.a's subdivision,
    and ``max_nets``, its budget of nets per level (all 24 checks together;
    :data:`certify.regularity.DEFAULT_MAX_NETS` by default, 1..:data:`certify.check.verify.MAX_NETS_OPTION`).
    A cap that is hit makes condition_5a "inconclusive", and its reason names the option to raise."""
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
    skipped = regularity_skipped({c.name: c.result for c in spectrum.claims})
    regularity = (skipped_regularity(skipped, max_depth) if skipped
                  else check_regularity(weights, blocks[1], max_depth=max_depth, max_nets=max_nets))
    timings["regularity"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    jacobian, jacobian_data = (skipped_jacobian(skipped, max_depth) if skipped
                               else check_jacobian(weights, regularity.eigenvector, max_depth=max_depth))
    timings["jacobian"] = time.perf_counter() - t0

    found = conditions + [symmetry, real] + spectrum.claims + regularity.claims + [jacobian]
    results = {c.name: c.result for c in found}
    reg_result, reg_values, reg_reason = regularity_verdict(results, N)
    found.append(Claim("regularity", "regular characteristic map, Remark 5.3",
                       "decision rule over the proven claims (certify.check.decisions.regularity_verdict)",
                       reg_result, reg_values, reg_reason))
    results["regularity"] = reg_result
    enc = _Exact()
    claims = [_claim_json(c, enc) for c in found]
    s, r = spectrum.summary, regularity.summary
    props = properties(results)
    reason = summary_reason(results, {c.name: c.reason for c in found}, N)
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
        "regularity": {"max_depth": r["max_depth"], "leaves": r["leaves"], "checks": r["checks"],
                       "certified": reg_result is True, "route": reg_values["route"],
                       "jacobian_max_depth": jacobian.values.get("max_depth", 0),
                       "jacobian_leaves": jacobian.values.get("leaves", 0)},
        "c1": props["c1"],
        "bounded_curvature": props["bounded_curvature"],
        "certified": props["certified"],
        "reason": reason,
    }
    content = {
        "schema": SCHEMA,
        "tool": {"name": "certify", "version": __version__},
        "scheme": {"name": scheme.name, "title": scheme.title, "reference": scheme.reference,
                   "sha256": scheme.sha256(), "definition": scheme.data},
        "N": N,
        "options": {"max_depth": max_depth, "max_nets": max_nets},
        "field": {"M": weights.field.M},
        "weights": {"alpha": [enc(w) for w in weights.values["alpha"]],
                    "beta": [enc(w) for w in weights.values["beta"]],
                    "gamma": [enc(w) for w in weights.values["gamma"]],
                    "reconstructed": list(weights.reconstructed)},
        "claims": claims,
        "spectrum": spectrum.data,
        "regularity": regularity.data,
        "jacobian": jacobian_data,
        "summary": summary,
    }
    return content, timings


def certificate_path(out_dir, scheme_name, N):
    return Path(out_dir) / scheme_name / f"N{N:03d}.json"


def write_atomic_text(path, text):
    """Write text (UTF-8) to path atomically: a crash leaves either the old file or the new one."""
    write_atomic_bytes(path, text.encode("utf-8"))


def write_atomic_bytes(path, data):
    """Write bytes to path atomically (a temporary file in the same folder, fsync, rename): a crash
    leaves either the old file or the new one, and an error removes the temporary file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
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


def document_text(content):
    """The text of a certificate file without a run block (the threshold and family certificates):
    canonical content and its hash, no date, so byte-reproducible."""
    canonical = canonical_json(content)
    return f'{{"certificate":{canonical},"content_sha256":"{text_hash(canonical)}"}}\n'
