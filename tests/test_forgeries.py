"""A corpus of forged certificates, each of which the checker must reject with exit 1 and one FAIL line
naming the claim or the datum; and positive controls that must verify.

Every forgery starts from a genuine certificate (the shipped archive, or a certificate produced here
for a variant scheme), changes one datum of its content and re-hashes it (:mod:`forgery`), so the
envelope is intact and only the replay can catch it.  Each case asserts the specific word that names
what was forged.
"""

import shutil
from fractions import Fraction

import pytest

import certify.check.envelope as envelope
from certify.check.errors import CheckFailure
from certify.check.verify import verify_file
from certify.cli import main

import forgery as fg

BASE = ("deng-ma", 6)          # the genuine certificate most forgeries start from


# ------------------------------------------------------------------ fixtures (built once per module)
@pytest.fixture(scope="module")
def genuine():
    return fg.load(*BASE)


@pytest.fixture(scope="module")
def divergent(tmp_path_factory):
    """The honest, not-certified certificate of the divergent Novara-Romani variant at N = 6."""
    root = tmp_path_factory.mktemp("divergent")
    scheme = fg.divergent_scheme(root)
    out = root / "out"
    assert main(["--scheme", str(scheme), "--N", "6", "--out", str(out)]) == 1      # not certified
    doc = fg.load("divergent", 6, out)
    s = doc["certificate"]["summary"]
    assert s["convergence"] is False and s["certified"] is False
    b, f, i = fg.largest_disc(doc["certificate"])
    centre = fg.dyadic(f["discs"][i]["centre"]["re"]["mid"])
    assert b["nu"] == 3 and abs(centre - Fraction(1863, 1000)) < Fraction(1, 1000)   # about 1.863 at nu = 3
    return doc


@pytest.fixture(scope="module")
def shallow(tmp_path_factory):
    """A genuine Deng-Ma N = 7 certificate produced with --max-depth 1: its depth-2 quadtree ends in
    'x' leaves (Condition 5.a inconclusive at the cap; regularity is proven by the Jacobian route)."""
    out = tmp_path_factory.mktemp("shallow")
    assert main(["--scheme", "deng-ma", "--N", "7", "--max-depth", "1", "--out", str(out)]) == 0
    doc = fg.load("deng-ma", 7, out)
    assert any("x" in c["tree"] for c in doc["certificate"]["regularity"]["checks"])
    return doc


def assert_rejected(path, *words):
    """Exit 1, exactly one FAIL line (for this file) holding every word, and nothing verified."""
    code, out = fg.verify(path)
    lines = fg.fail_lines(out)
    assert code == 1 and len(lines) == 1, out
    assert lines[0].startswith("FAIL ") and f"{path}: " in lines[0], out
    for word in words:
        assert word in lines[0], f"{word!r} not in: {lines[0]}"
    assert "0 of 1 certificates verified" in out
    return lines[0]


# ------------------------------------------------------------------ edits of the genuine certificate
def _negate_radius(c):
    """A disc off the real axis: negating its radius changes neither Smith's inequality nor the
    disjointness test (both square it) nor real_proven (|Im z| > rho either way)."""
    fg.edit_disc(c, next(fg.discs(c, real=False)), lambda d: d["radius"]["mid"].__setitem__(0, -d["radius"]["mid"][0]))


def _halve_radius(c):
    """A disc of a factor of degree >= 2 whose radius is halved until it is below Smith's radius
    (the recorded radii exceed it 3 to 40 times, so one halving leaves a valid disc): the disc with
    the least slack, its mantissa halved until the radius is under Smith's radius / 2."""
    site = min(fg.discs(c, min_degree=2),
               key=lambda s: fg.dyadic(s[3]["radius"]["mid"]) / fg.approx_smith_radius(c, s))
    smith, halvings = fg.approx_smith_radius(c, site), 0
    while fg.dyadic(site[3]["radius"]["mid"]) / 2 ** halvings >= smith / 2:
        halvings += 1
    assert halvings >= 2
    fg.edit_disc(c, site, lambda d: d["radius"]["mid"].__setitem__(0, d["radius"]["mid"][0] >> halvings))


def _shift_centre(c):
    fg.edit_disc(c, next(fg.discs(c, min_degree=2)), lambda d: fg.bump_mantissa(d["centre"]["re"]["mid"]))


def _drop_piece(c):
    pieces = fg.block(c, 1)["pieces"]
    del pieces[len(pieces) // 2]


def _exact_multiplicity(delta):
    def edit(c):
        root = fg.block(c, 1)["exact_roots"][0]
        root["multiplicity"] += delta
        c["spectrum"]["blocks"][1]["multiplicity_total"] += delta
    return edit


def _factor_multiplicity(value):
    def edit(c):
        fg.block(c, 1)["factors"][0]["multiplicity"] = value
    return edit


def _huge_exponent_radius(c):
    fg.edit_disc(c, next(fg.discs(c, min_degree=2)), lambda d: d["radius"].__setitem__("mid", [1, 10 ** 12]))


def _huge_exponent_eigenvector(c):
    c["regularity"]["eigenvector"]["balls"][3]["re"]["mid"] = [1, 10 ** 12]


def _zero_denominator_value(c):
    fg.claim(c, "2.a")["values"]["A_1"] = "1/0"


def _zero_denominator_weight(c):
    c["weights"]["beta"][0] = "1/0"


def _zero_denominator_root(c):
    fg.block(c, 1)["exact_roots"][0]["value"] = "1/0"


def _path_like_name(c):
    """'../../x' as the scheme's name in the certificate, the embedded definition and its hash."""
    c["scheme"]["name"] = c["scheme"]["definition"]["name"] = c["summary"]["scheme"] = "../../x"
    c["scheme"]["sha256"] = fg.content_hash(c["scheme"]["definition"])


def _unsafe_name(c):
    """An unsafe scheme name that is a valid folder name (so only the name rule can catch it)."""
    c["scheme"]["name"] = c["scheme"]["definition"]["name"] = c["summary"]["scheme"] = "Deng Ma"
    c["scheme"]["sha256"] = fg.content_hash(c["scheme"]["definition"])


def _passing_leaf_over_failing_net(c):
    """Check q's subtree '1' + four leaves replaced by one passing leaf '0' (the producer split that
    node because its net fails Condition 5.a); depth and leaf counts recorded to match."""
    q = next(q for q, e in enumerate(c["regularity"]["checks"]) if fg.leaf_split(e["tree"]) is not None)
    tree = c["regularity"]["checks"][q]["tree"]
    start = fg.leaf_split(tree)
    fg.set_tree(c, q, tree[:start] + "0" + tree[fg.subtree_end(tree, start):])


def _flip_result(c):
    fg.claim(c, "convergence")["result"] = False


def _remove_claim(c):
    c["claims"] = [x for x in c["claims"] if x["name"] != "bounded_curvature_spectrum"]


def _duplicate_claim(c):
    c["claims"].append(dict(fg.claim(c, "1.a")))


def _move_eigenvector_ball(c):
    fg.bump_mantissa(c["regularity"]["eigenvector"]["balls"][3]["re"]["mid"])


def _move_initial_net(c):
    nets = c["regularity"]["fixed_point"]["initial_nets"]
    for side in ("lo", "hi"):
        nets[side][3][2][4] += 1 << 20          # the interval moved by 2^20 grid units (2^-24)


def _field(c):
    c["field"]["M"] *= 2


def _weight(c):
    w = Fraction(c["weights"]["beta"][0])
    c["weights"]["beta"][0] = str(w + Fraction(1, 1024))


def _tool_version(c):
    c["tool"]["version"] = "0.2.0"


def _schema(c):
    c["schema"] = "certify-certificate/2"


# name -> (edit of the genuine content, words the FAIL line must hold)
FORGERIES = {
    "negative Smith-disc radius": (_negate_radius, ["block_spectra", "radius"]),
    "radius below Smith's bound": (_halve_radius, ["block_spectra", "radius"]),
    "disc centre shifted": (_shift_centre, ["block_spectra", "disc"]),
    "piece dropped": (_drop_piece, ["block_spectra", "pieces"]),
    "exact root multiplicity +1": (_exact_multiplicity(+1), ["block_spectra", "multiplicity"]),
    "exact root multiplicity -1": (_exact_multiplicity(-1), ["block_spectra", "multiplicity"]),
    "factor multiplicity 0": (_factor_multiplicity(0), ["block_spectra", "multiplicity"]),
    "factor multiplicity -1": (_factor_multiplicity(-1), ["block_spectra", "multiplicity"]),
    "huge exponent in a disc radius": (_huge_exponent_radius, ["block_spectra", "radius"]),
    "huge exponent in an eigenvector ball": (_huge_exponent_eigenvector, ["eigenvector", "v_4"]),
    "1/0 as a claim value": (_zero_denominator_value, ["2.a", "A_1", "1/0"]),
    "1/0 as a weight": (_zero_denominator_weight, ["weights", "beta"]),
    "1/0 as an exact root": (_zero_denominator_root, ["block_spectra", "1/0"]),
    "path-like scheme name": (_path_like_name, ["scheme", "../../x"]),
    "unsafe scheme name": (_unsafe_name, ["scheme", "safe name"]),
    "passing leaf over a failing net": (_passing_leaf_over_failing_net, ["condition_5a", "fails Condition 5.a"]),
    "claim result flipped": (_flip_result, ["claim convergence", "result"]),
    "claim removed": (_remove_claim, ["claims", "missing bounded_curvature_spectrum"]),
    "claim duplicated": (_duplicate_claim, ["claims", "1.a", "twice"]),
    "eigenvector ball moved": (_move_eigenvector_ball, ["claim eigenvector", "v_4"]),
    "initial net entry moved": (_move_initial_net, ["condition_5a", "initial net"]),
    "field M changed": (_field, ["field", "M"]),
    "weight changed": (_weight, ["weights", "beta[1]"]),
    "tool version changed": (_tool_version, ["tool"]),
    "schema changed": (_schema, ["schema"]),
}


@pytest.mark.parametrize("what", sorted(FORGERIES))
def test_forgery_is_rejected(genuine, tmp_path, what):
    edit, words = FORGERIES[what]
    doc = fg.forge(genuine, edit)
    folder = BASE[0] if what in ("path-like scheme name",) else None
    path = fg.write(doc, tmp_path, folder)
    assert_rejected(path, *words)
    with pytest.raises(CheckFailure):          # the same through the library call
        verify_file(path)


# ------------------------------------------------------------------ forgeries needing other bases
def test_x_leaf_marked_passing(shallow, tmp_path):
    """In a certificate produced with --max-depth 1, the failing leaves 'x' of a check are turned
    into passing leaves '0' and the check recorded as passed: the nets at those leaves fail (i)."""
    def edit(c):
        q = next(q for q, e in enumerate(c["regularity"]["checks"]) if "x" in e["tree"])
        entry = c["regularity"]["checks"][q]
        fg.set_tree(c, q, entry["tree"].replace("x", "0"))
        entry["passed"] = True
    path = fg.write(fg.forge(shallow, edit), tmp_path)
    assert_rejected(path, "condition_5a", "fails Condition 5.a")


def test_summary_flipped_on_a_negative_certificate(divergent, tmp_path):
    """The honest negative certificate replays; its summary flipped to certified does not."""
    honest = fg.write(divergent, tmp_path / "honest")
    code, out = fg.verify(honest)
    assert code == 0 and "NOT certified" in out, out
    for key in ("certified", "c1", "convergence"):
        doc = fg.forge(divergent, lambda c: c["summary"].__setitem__(key, True))
        assert_rejected(fg.write(doc, tmp_path / key), "summary")


def test_divergent_variant_dressed_as_certified(divergent, tmp_path):
    """The review's forgery (steps in :func:`forgery.forge_certified`): the eigenvalue ~1.863 that
    breaks convergence at nu = 3 is 'proven small' by a Smith disc of radius -7 2^-2, every claim and
    the summary say certified (Condition 5.a from the genuine Novara-Romani N = 6, whose block 1 is
    the variant's), re-hashed.  The negative radius is the only false datum."""
    donor = fg.load("novara-romani", 6)["certificate"]
    assert fg.canonical_json(fg.block(divergent["certificate"], 1)) == fg.canonical_json(fg.block(donor, 1))
    doc = fg.forge(divergent, lambda c: fg.forge_certified(c, donor))
    c = doc["certificate"]
    b, f, i = fg.largest_disc(c)
    assert f["discs"][i]["radius"]["mid"] == [-7, -2] and f["discs"][i]["real_proven"] is False
    assert c["summary"]["certified"] is True and fg.claim(c, "convergence")["result"] is True
    assert Fraction(b["max_other_modulus"]) < Fraction(1, 4)
    assert_rejected(fg.write(doc, tmp_path), "block_spectra", "radius")


def test_scheme_folder_swapped(tmp_path):
    """A genuine Deng-Ma certificate copied into a folder named after another scheme."""
    dst = tmp_path / "novara-romani" / "N005.json"
    dst.parent.mkdir()
    shutil.copy(fg.ARCHIVE / "deng-ma" / "N005.json", dst)
    assert_rejected(dst, "deng-ma", "folder")


@pytest.mark.parametrize("place", ["run", "content"])
def test_deeply_nested_json(genuine, tmp_path, place):
    """A list nested 10^6 deep, in the unhashed run block or in the (re-hashed) content."""
    path = fg.write_text(tmp_path, BASE[0], fg.file_name(genuine), fg.deep_json(genuine, place))
    assert_rejected(path, "nested")


def test_oversized_file_rejected_before_parsing(genuine, tmp_path, monkeypatch):
    """With the size limit lowered to 1000 bytes, a genuine file is rejected on its size, and the
    JSON parser is never called."""
    path = fg.write(genuine, tmp_path)
    parsed = []

    class NoJSON:
        @staticmethod
        def loads(*args, **kwargs):
            parsed.append(1)
            raise AssertionError("parsed")
    monkeypatch.setattr(envelope, "MAX_FILE_BYTES", 1000)
    monkeypatch.setattr(envelope, "json", NoJSON)
    assert_rejected(path, "exceeds the limit of 1000 bytes")
    assert parsed == []


def test_sparse_file_over_the_real_limit(genuine, tmp_path):
    """A genuine file extended to the real limit + 1 byte (sparse: nothing is written)."""
    path = fg.write(genuine, tmp_path)
    with open(path, "r+b") as fh:
        fh.truncate(envelope.MAX_FILE_BYTES + 1)
    assert_rejected(path, "exceeds the limit")


# ------------------------------------------------------------------ positive controls
def test_genuine_certificate_verifies(genuine, tmp_path):
    code, out = fg.verify(fg.write(genuine, tmp_path))
    assert code == 0 and out.startswith("OK ") and "certified" in out and "1 of 1 certificates verified" in out, out


def test_claims_in_any_order_verify(genuine, tmp_path):
    doc = fg.forge(genuine, lambda c: c["claims"].reverse())
    assert doc["content_sha256"] != genuine["content_sha256"]
    code, out = fg.verify(fg.write(doc, tmp_path))
    assert code == 0 and "1 of 1 certificates verified" in out, out


def test_one_corrupt_file_among_genuine_ones(tmp_path):
    """A folder of three Deng-Ma certificates, N005 forged with "1/0": one FAIL line, for that file."""
    for N in (5, 6, 7):
        doc = fg.load("deng-ma", N)
        if N == 5:
            doc = fg.forge(doc, _zero_denominator_value)
        fg.write(doc, tmp_path)
    code, out = fg.verify(tmp_path)
    lines = fg.fail_lines(out)
    assert code == 1 and len(lines) == 1 and "N005.json" in lines[0] and "1/0" in lines[0], out
    assert out.count("\nOK ") + out.startswith("OK ") == 2 and "2 of 3 certificates verified" in out, out
