"""Forged certificates, built from genuine ones, for the checker's negative tests (test helper only).

A forgery is a genuine certificate of the shipped archive (``certificates/<scheme>/NXXX.json``, tool
0.3.0) with one edit applied to its content ``doc["certificate"]``, re-hashed
(``content_sha256`` = :func:`certify.model.canonical.content_hash` of the edited content) so that the
envelope is intact and only the replay of the claims can catch it, written to
``<root>/<folder>/NXXX.json`` (the checker binds a certificate to a folder named after its scheme;
``folder`` defaults to that name).

Pieces:

- :func:`load`, :func:`forge`, :func:`rehash`, :func:`write`, :func:`write_text`, :func:`verify`:
  read a genuine certificate, apply an edit to a deep copy, write it, run the checker
  (:func:`certify.check.verify.verify_paths`) and return its exit code and output;
- edits and their helpers (:func:`claim`, :func:`discs`, :func:`bump_mantissa`, :func:`leaf_split`,
  ...): each names the datum it changes;
- :func:`deep_json`: the text of a certificate with a list nested 10^6 deep written by hand (the
  standard library cannot serialise it), re-hashed where it sits in the content;
- :func:`divergent_scheme`, :func:`forge_certified`: the divergent Novara-Romani variant of the review
  (gamma_{2j} += (-1)^(j-1)/4) and the forgery that dresses its negative certificate as certified.

Nothing here is used by the package; the checker never sees this module.
"""

import copy
import io
import json
from fractions import Fraction
from math import isqrt
from pathlib import Path

from certify.check.verify import verify_paths
from certify.model.canonical import canonical_json, content_hash, text_hash
from certify.model.scheme import SCHEMES_DIR

ARCHIVE = Path(__file__).resolve().parent.parent / "certificates"
DEEP = 10 ** 6                     # nesting depth of the hand-written deep list
_PLACEHOLDER = "__forgery_deep_list__"


# ------------------------------------------------------------------ reading, forging, writing, checking
def load(scheme, N, root=ARCHIVE):
    """The parsed document of the certificate root/<scheme>/NXXX.json (a fresh copy each call)."""
    return json.loads((Path(root) / scheme / f"N{N:03d}.json").read_text())


def rehash(doc):
    """Recompute content_sha256 of doc from its (edited) content, as a forger would."""
    doc["content_sha256"] = content_hash(doc["certificate"])
    return doc


def forge(doc, edit, rehashed=True):
    """A deep copy of doc with ``edit(content)`` applied to its content and (by default) re-hashed."""
    out = copy.deepcopy(doc)
    edit(out["certificate"])
    return rehash(out) if rehashed else out


def file_name(doc):
    return f"N{doc['certificate']['N']:03d}.json"


def write_text(root, folder, name, text):
    """Write text to root/folder/name; returns the path."""
    path = Path(root) / folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def write(doc, root, folder=None):
    """Write doc to root/<folder>/NXXX.json (folder: the content's scheme name unless given)."""
    folder = doc["certificate"]["scheme"]["name"] if folder is None else folder
    return write_text(root, folder, file_name(doc), json.dumps(doc))


def verify(*paths, **options):
    """(exit code, output) of the checker on paths (files or folders)."""
    out = io.StringIO()
    code = verify_paths([str(p) for p in paths], out=out, **options)
    return code, out.getvalue()


def fail_lines(output):
    return [line for line in output.splitlines() if line.startswith("FAIL")]


# ------------------------------------------------------------------ navigating a certificate's content
def claim(content, name):
    """The recorded claim of that name."""
    return next(c for c in content["claims"] if c["name"] == name)


def block(content, nu):
    return content["spectrum"]["blocks"][nu]


def discs(content, min_degree=1, real=None):
    """(nu, k, i, disc) for every recorded Smith disc i of factor k of a recomputed block nu, for
    factors of degree >= min_degree (real: True = only discs with a real centre, False = only discs
    off the real axis)."""
    for b in content["spectrum"]["blocks"]:
        if b["derived"]:
            continue
        for k, f in enumerate(b["factors"]):
            if f["degree"] < min_degree:
                continue
            for i, d in enumerate(f["discs"]):
                on_axis = d["centre"]["im"]["mid"][0] == 0
                if real is None or real == on_axis:
                    yield b["nu"], k, i, d


def edit_disc(content, site, change):
    """Apply change(disc) to the disc at site = (nu, k, i, ...) of a recomputed block and to the same
    disc of every block recorded as derived from nu (its conjugate: same radius and real part), so
    that the derived blocks stay the conjugates of the forged one."""
    nu, k, i = site[:3]
    for b in content["spectrum"]["blocks"]:
        if b["nu"] == nu or b["derived_from"] == nu:
            change(b["factors"][k]["discs"][i])


def bump_mantissa(pair):
    """Change a leading binary digit of the mantissa of a dyadic [m, e]: a change of about 1/4 of
    its value, far beyond any recorded radius."""
    m = int(pair[0])
    pair[0] = m + (1 << max(abs(m).bit_length() - 3, 0)) if m else 1


def dyadic(pair):
    m, e = pair
    return Fraction(m) * Fraction(2) ** e


def approx_smith_radius(content, site):
    """Smith's radius d |f(z_i)| / prod_{j != i} |z_i - z_j| of the disc at site = (nu, k, i, ...),
    approximately (mpmath, 256 bits; it guides the choice of a forged radius, it decides nothing)."""
    import mpmath
    nu, k, i = site[:3]
    f = content["spectrum"]["blocks"][nu]["factors"][k]
    with mpmath.workprec(256):
        def number(obj):                            # "p/q" or {"M": M, "coeffs": [...]}
            if isinstance(obj, str):
                return mpmath.mpf(Fraction(obj).numerator) / Fraction(obj).denominator
            return sum(mpmath.mpf(Fraction(c).numerator) / Fraction(c).denominator
                       * mpmath.expjpi(mpmath.mpf(2 * t) / obj["M"]) for t, c in enumerate(obj["coeffs"]))

        def real(pair):
            q = dyadic(pair)
            return mpmath.mpf(q.numerator) / q.denominator
        coeffs = [number(c) for c in f["coeffs"]]
        zs = [mpmath.mpc(real(d["centre"]["re"]["mid"]), real(d["centre"]["im"]["mid"])) for d in f["discs"]]
        z = zs[i]
        value = mpmath.mpc(0)
        for a in reversed(coeffs):                  # Horner, highest degree first
            value = value * z + a
        distances = mpmath.fprod([abs(z - w) for j, w in enumerate(zs) if j != i])
        return (len(coeffs) - 1) * abs(value) / distances


# ------------------------------------------------------------------ quadtrees (preorder strings)
def subtree_end(tree, start):
    """The index just after the subtree of the preorder quadtree string that starts at ``start``."""
    need, pos = 1, start
    while need:
        need += 3 if tree[pos] == "1" else -1
        pos += 1
    return pos


def leaf_split(tree):
    """The start of the first node '1' whose four children are leaves ('1' + four of '0'/'x')."""
    for pos in range(len(tree) - 4):
        if tree[pos] == "1" and all(c in "0x" for c in tree[pos + 1:pos + 5]):
            return pos
    return None


def tree_counts(tree):
    """(depth, leaves) of a preorder quadtree string."""
    depth, leaves, stack = 0, 0, [0]
    for symbol in tree:
        d = stack.pop()
        if symbol == "1":
            stack += [d + 1] * 4
        else:
            leaves, depth = leaves + 1, max(depth, d)
    return depth, leaves


def set_tree(content, q, tree):
    """Record tree for check q with the depth and leaf count it has (so only its leaves can be wrong)."""
    entry = content["regularity"]["checks"][q]
    entry["tree"] = tree
    entry["depth"], entry["leaves"] = tree_counts(tree)
    _recount_regularity_summary(content)


def _recount_regularity_summary(content):
    checks = content["regularity"]["checks"]
    reg = content["summary"]["regularity"]
    reg["max_depth"] = max(c["depth"] for c in checks)
    reg["leaves"] = sum(c["leaves"] for c in checks)


# ------------------------------------------------------------------ hand-written deep JSON
def deep_json(doc, place):
    """The file text of doc with a list nested DEEP levels deep written at ``place``: "run" (outside
    the hashed content: the hash stays the genuine one) or "content" (as the value of
    ``summary.reason``, with content_sha256 the SHA-256 of the canonical text so written, as a forger
    would compute it by hand).  Neither json.dumps nor json.loads can handle this depth."""
    deep = "[" * DEEP + "]" * DEEP
    doc = copy.deepcopy(doc)
    quoted = json.dumps(_PLACEHOLDER)
    if place == "run":
        doc["run"] = _PLACEHOLDER
        return json.dumps(doc).replace(quoted, deep)
    doc["certificate"]["summary"]["reason"] = _PLACEHOLDER
    canonical = canonical_json(doc["certificate"]).replace(quoted, deep)
    run = canonical_json(doc.get("run", {}))
    return f'{{"certificate":{canonical},"content_sha256":"{text_hash(canonical)}","run":{run}}}\n'


# ------------------------------------------------------------------ the divergent N = 6 variant (review)
DIVERGENT_GAMMA = ('gamma = { default = "(-1)^(j-1)/4", "1" = "81/256 + 1/4", "2" = "-9/256 - 1/4", '
                   '"N" = "-9/256 - 1/4" }')


def divergent_scheme(folder, name="divergent"):
    """schemes/novara-romani.toml with every gamma_{2j} shifted by (-1)^(j-1)/4, written to
    folder/<name>.toml.  In [valence.general] the default 0 becomes (-1)^(j-1)/4 and the overrides
    j = 1, 2 and N get +1/4, -1/4 and -1/4: the "N" override is meant for N = 6 (j = 6, sign -);
    at N = 6 the signs over j = 1..6 are +, -, +, -, +, -.  Its subdivision does not converge at N = 6
    (an eigenvalue about 1.863 in block nu = 3)."""
    text = (SCHEMES_DIR / "novara-romani.toml").read_text()
    original = 'gamma = { default = "0", "1" = "81/256", "2" = "-9/256", "N" = "-9/256" }'
    assert original in text and 'name = "novara-romani"' in text, "schemes/novara-romani.toml has changed"
    text = text.replace(original, DIVERGENT_GAMMA).replace('name = "novara-romani"', f'name = "{name}"')
    path = Path(folder) / f"{name}.toml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def largest_disc(content):
    """(block, factor, index) of the recorded disc with the largest centre modulus (recomputed blocks)."""
    best = None
    for b in content["spectrum"]["blocks"]:
        if b["derived"]:
            continue
        for f in b["factors"]:
            for i, d in enumerate(f["discs"]):
                x, y = dyadic(d["centre"]["re"]["mid"]), dyadic(d["centre"]["im"]["mid"])
                if best is None or x * x + y * y > best[0]:
                    best = (x * x + y * y, b, f, i)
    return best[1:]


def _decimal_up(t, digits=12):
    """A decimal string >= t (t > 0), with `digits` decimals."""
    scaled = t * 10 ** digits
    n = -((-scaled.numerator) // scaled.denominator)
    return f"{n // 10 ** digits}.{n % 10 ** digits:0{digits}d}"


_MAP_CLAIMS = ("eigenvector", "condition_5a", "jacobian", "regularity")


def forge_certified(content, donor):
    """Dress the negative certificate of the divergent variant as a certified one (in place);
    ``donor`` is the content of the genuine Novara-Romani N = 6 certificate.

    1. The eigenvalue that breaks convergence is the root of largest modulus (about 1.863, real, in
       block nu = 3); its Smith disc D(z, rho) gets the radius rho = -7 2^-2 = -1.75 (a ball
       {"mid": [-7, -2], "rad": [0, 0]}).  Read naively, |z| + rho is then about 0.113, so "every
       root of this disc has modulus < 1/4": the disc would prove the eigenvalue small.  Smith's
       inequality d^2 |f(z)|^2 <= rho^2 prod |z - z_j|^2 and the disjointness test
       (rho_i + rho_j)^2 < |z_i - z_j|^2 hold for this rho, as they only see squares.
    2. The disc is marked not real (``real_proven`` false: |Im z| = 0 > rho), and its
       ``modulus_upper`` and the block's ``max_other_modulus`` are lowered to the smallest bound
       that the forged disc satisfies (|z| + rho, rounded up, but not below the block's other
       moduli); the summary's ``max_other_modulus`` becomes the largest of the blocks' bounds.
    3. The claims are set to what a certified certificate says: convergence, c1_spectrum and
       bounded_curvature_spectrum true with empty reasons, and in ``condition4_vs_spectrum`` every
       block's spectral bound true (the replayed value once the disc is believed).
    4. The summary: convergence, C1 spectrum, bounded-curvature spectrum, c1, bounded_curvature and
       certified true, reason empty.

    0. The characteristic map: the gamma shift (-1)^(j-1)/4 changes only C_{N/2} (sum_j (-1)^(j-1)
       omega^((j-1) nu) vanishes unless nu = N/2), so block nu = 1, its eigenvector of 1/2 and the 24
       control nets are those of the genuine scheme.  The producer does not compute them once the
       spectrum rules C1 out, so the forger copies the donor's ``regularity`` record, its claims
       ``eigenvector``, ``condition_5a``, ``jacobian`` and ``regularity``, its ``jacobian`` record and its
       ``summary.regularity``: genuine
       data for this variant.

    The caller re-hashes.  Every recorded number other than that radius is what the checker would
    replay if it believed the negative radius, so only the radius can be caught.
    """
    content["regularity"] = copy.deepcopy(donor["regularity"])
    content["jacobian"] = copy.deepcopy(donor["jacobian"])
    content["summary"]["regularity"] = copy.deepcopy(donor["summary"]["regularity"])
    content["claims"] = [copy.deepcopy(claim(donor, c["name"])) if c["name"] in _MAP_CLAIMS else c
                         for c in content["claims"]]
    b, f, i = largest_disc(content)
    d = f["discs"][i]
    d["radius"] = {"mid": [-7, -2], "rad": [0, 0], "decimal": "[-1.75 +/- 0]"}
    d["real_proven"] = False
    x, y, rho = dyadic(d["centre"]["re"]["mid"]), dyadic(d["centre"]["im"]["mid"]), dyadic(d["radius"]["mid"])
    scale = 1 << 80
    modulus = Fraction(isqrt(int((x * x + y * y) * scale * scale)) + 1, scale)     # > |z|
    others = [Fraction(e["modulus_upper"]) for g in b["factors"] for j, e in enumerate(g["discs"])
              if (g, j) != (f, i)]
    bound = _decimal_up(max([modulus + rho] + others))
    d["modulus_upper"] = bound
    b["max_other_modulus"] = bound
    for name in ("convergence", "c1_spectrum", "bounded_curvature_spectrum"):
        claim(content, name).update(result=True, reason="")
    for per_nu in claim(content, "condition4_vs_spectrum")["values"]["per_nu"].values():
        per_nu["spectral_bound"] = True
    s = content["summary"]
    s.update(convergence=True, c1_spectrum=True, bounded_curvature_spectrum=True, c1=True,
             bounded_curvature=True, certified=True, reason="")
    s["max_other_modulus"] = max((e["max_other_modulus"] for e in content["spectrum"]["blocks"]), key=Fraction)
    return content
