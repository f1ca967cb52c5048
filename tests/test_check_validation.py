"""The checker validates every recorded datum before it uses it (issue 8).

Each case copies a genuine certificate of the archive into tmp_path/<scheme>/NXXX.json, corrupts one
datum, recomputes ``content_sha256`` (so only the replay can catch it) and requires exit status 1
with exactly one FAIL line whose message names the claim and the datum -- the validating decoder's
message, not the generic "malformed certificate data" wrapper and not a traceback.  Many of these
corruptions were accepted before (a bool or a float for an integer compares equal to it; a negative
radius was seen only through its square), others were tracebacks ("1/0", 2^(10^12)).

The last tests build the review's forgery: a divergent Novara-Romani variant at N = 6 dressed as
certified by a Smith disc of radius -7 2^-2.
"""

import copy
import json
from fractions import Fraction
from functools import lru_cache
from pathlib import Path

import pytest

import certify.check.decode as decode
import certify.check.replay_spectrum as rs
from certify.check.replay_regularity import MAX_TREE_CHARS, MAX_TREE_DEPTH, MAX_TREES_CHARS
from certify.check.verify import verify_paths
from certify.cli import main
from certify.model.canonical import content_hash
from helpers import write_variant

ARCHIVE = Path(__file__).resolve().parent.parent / "certificates"
NR5, DM6 = ("novara-romani", 5), ("deng-ma", 6)


@lru_cache(maxsize=None)
def _genuine_text(scheme, N):
    return (ARCHIVE / scheme / f"N{N:03d}.json").read_text()


def write(doc, root):
    """doc, re-hashed, as root/<scheme>/NXXX.json."""
    c = doc["certificate"]
    doc["content_sha256"] = content_hash(c)
    path = Path(root) / c["scheme"]["name"] / f"N{c['N']:03d}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(doc))
    return path


def forged(root, base, edit):
    doc = json.loads(_genuine_text(*base))
    edit(doc["certificate"])
    return write(doc, root)


def verify(path, capsys):
    code = verify_paths([str(path)])
    out = capsys.readouterr()
    assert "Traceback" not in out.out + out.err
    return code, out.out


def rejection(path, capsys):
    """The one-line message of the single FAIL line (after '<path>: ')."""
    code, out = verify(path, capsys)
    lines = [line for line in out.splitlines() if line.startswith("FAIL")]
    assert code == 1 and len(lines) == 1 and "0 of 1 certificates verified" in out, out
    message = lines[0].split(f"{path}: ", 1)[1]
    assert "malformed certificate data" not in message and "checker error" not in message, message
    return message


# ------------------------------------------------------------------ where the data are
def blk(c, nu):
    return c["spectrum"]["blocks"][nu]


def factor(c, nu=1, k=0):
    return blk(c, nu)["factors"][k]


def disc(c, nu=1, k=0, i=0):
    return factor(c, nu, k)["discs"][i]


def claim(c, name):
    return next(x for x in c["claims"] if x["name"] == name)


def lam(c):
    return claim(c, "c1_spectrum")["values"]["lambda"]


def check(c, q=0):
    return c["regularity"]["checks"][q]


def fixed(c):
    return c["regularity"]["fixed_point"]


def net(c, side="lo", q=3):
    return fixed(c)["initial_nets"][side][q]


def setter(get, key, value):
    """An edit that sets get(c)[key] = value."""
    def edit(c):
        get(c)[key] = value
    return edit


def _deep_tree(c):
    """A tree of depth MAX_TREE_DEPTH + 1 (the leftmost path split 41 times), recorded as depth 40."""
    d = MAX_TREE_DEPTH + 1
    tree = "1" * d + "0000" + "000" * (d - 1)
    check(c).update(tree=tree, depth=MAX_TREE_DEPTH, leaves=tree.count("0"))


def _drop(get, index):
    def edit(c):
        del get(c)[index]
    return edit


def _lo_above_hi(c):
    net(c, "lo")[2][4] = net(c, "hi")[2][4] + 1


S = "claim block_spectra: "
# name -> (base certificate, edit, the FAIL message or its beginning)
CASES = {
    # disc radii and ball half-widths: >= 0; dyadics within the documented bounds
    "negative disc radius": (
        NR5, setter(lambda c: disc(c)["radius"], "mid", [-7, -2]),
        S + "block 1: factor 0: disc 0 radius: negative radius -7 2^-2"),
    "negative disc radius in a derived block": (
        NR5, setter(lambda c: disc(c, nu=4)["radius"], "mid", [-7, -2]),
        S + "block 4: factor 0: disc 0 radius: negative radius -7 2^-2"),
    "negative half-width of a disc centre": (
        NR5, setter(lambda c: disc(c, i=1)["centre"]["im"], "rad", [-1, -80]),
        S + "block 1: factor 0: disc 1 centre (im): negative radius -1 2^-80"),
    "negative half-width of a radius ball": (
        DM6, setter(lambda c: disc(c)["radius"], "rad", [-3, -90]),
        S + "block 1: factor 0: disc 0 radius: negative radius -3 2^-90"),
    "exponent 10^12 in a disc radius": (
        NR5, setter(lambda c: disc(c)["radius"], "mid", [1, 10 ** 12]),
        S + "block 1: factor 0: disc 0 radius: 1000000000000 is outside -65536..65536"),
    "float mantissa of a disc centre": (
        NR5, setter(lambda c: disc(c)["centre"]["re"], "mid", [1.5, -3]),
        S + "block 1: factor 0: disc 0 centre (re): expected an integer, found float"),
    "disc centre not a ball": (
        NR5, setter(lambda c: disc(c)["centre"], "re", "0.03"),
        S + "block 1: factor 0: disc 0 centre (re): expected an object, found str"),
    # exact values: nonzero denominators, the field's reduced form
    "1/0 as an exact root": (
        NR5, setter(lambda c: blk(c, 1)["exact_roots"][0], "value", "1/0"),
        S + "block 1: exact root 0 value: '1/0' has a zero denominator"),
    "1/0 in a charpoly": (
        NR5, setter(lambda c: blk(c, 2)["pieces"][1]["charpoly"], 0, "1/0"),
        S + "block 2: piece 1 charpoly coefficient 0: '1/0' has a zero denominator"),
    "1/0 inside a cyclotomic coefficient": (
        NR5, setter(lambda c: factor(c)["coeffs"][1]["coeffs"], 0, "1/0"),
        S + "block 1: factor 0 coefficient 1 (coefficient 0): '1/0' has a zero denominator"),
    "exact value of another field": (
        NR5, setter(lambda c: factor(c)["coeffs"][1], "M", 10),
        S + "block 1: factor 0 coefficient 1: an element of Q(zeta_10), not in the form reduced in Q(zeta_5)"),
    "exact value not reduced mod Phi_M": (
        NR5, lambda c: factor(c)["coeffs"][1]["coeffs"].append("1"),
        S + "block 1: factor 0 coefficient 1 (coeffs): 5 entries exceed the limit 4"),
    # counts and multiplicities: non-negative integers, not booleans or floats
    "multiplicity true": (
        NR5, setter(lambda c: blk(c, 0)["exact_roots"][0], "multiplicity", True),
        S + "block 0: exact root 0 multiplicity: expected an integer, found bool"),
    "multiplicity 1.0": (
        NR5, setter(lambda c: blk(c, 0)["exact_roots"][0], "multiplicity", 1.0),
        S + "block 0: exact root 0 multiplicity: expected an integer, found float"),
    "factor multiplicity 0": (
        NR5, setter(factor, "multiplicity", 0),
        S + "block 1: factor 0 multiplicity: 0 is outside 1..43"),
    "by_piece count -1": (
        NR5, setter(lambda c: blk(c, 0)["exact_roots"][0], "by_piece", {"0": -1}),
        S + "block 0: exact root 0 by_piece[0]: -1 is outside 0..43"),
    "multiplicity_total 43.0": (
        NR5, setter(lambda c: blk(c, 2), "multiplicity_total", 43.0),
        S + "block 2 multiplicity_total: expected an integer, found float"),
    "eta multiplicity 6.0": (
        NR5, setter(lambda c: c["spectrum"], "eta_multiplicity", 6.0),
        "claim eta_multiplicity: the spectrum data's eta multiplicity or Fourier indices do not replay"),
    # indices in range
    "by_piece key not canonical": (
        NR5, setter(lambda c: blk(c, 0)["exact_roots"][0], "by_piece", {"00": 1}),
        S + "block 0: exact root 0 by_piece key: '00' is not an index written as 0, 1, 2, ..."),
    "by_piece key beyond the pieces": (
        NR5, setter(lambda c: blk(c, 0)["exact_roots"][0], "by_piece", {"36": 1}),
        S + "block 0: exact root 0 by_piece key: 36 is outside 0..35"),
    "piece index 43": (
        NR5, setter(lambda c: blk(c, 1)["pieces"][0], "indices", [43]),
        S + "block 1: piece 0 index: 43 is outside 0..42"),
    "piece index a string": (
        NR5, setter(lambda c: blk(c, 1)["pieces"][0], "indices", ["0"]),
        S + "block 1: piece 0 index: expected an integer, found str"),
    "factor source beyond the pieces": (
        NR5, setter(factor, "sources", [99]),
        S + "block 1: factor 0 source: 99 is outside 0.."),
    "derived_from beyond the blocks": (
        NR5, setter(lambda c: blk(c, 3), "derived_from", 7),
        S + "block 3 derived_from: 7 is outside 0..4"),
    "nu 2.0": (
        NR5, setter(lambda c: blk(c, 2), "nu", 2.0),
        S + "block 2 nu: expected an integer, found float"),
    "header N 5.0": (
        NR5, setter(lambda c: c["spectrum"], "N", 5.0),
        S + "spectrum N: expected an integer, found float"),
    # strings and booleans
    "label not a string": (
        NR5, setter(lambda c: blk(c, 1)["pieces"][0], "label", 0),
        S + "block 1: piece 0 label: expected a string, found int"),
    "real_proven 0": (
        NR5, setter(disc, "real_proven", 0),
        S + "block 1: factor 0: disc 0 real_proven: expected true or false, found int"),
    "discs_disjoint 'true'": (
        NR5, setter(factor, "discs_disjoint", "true"),
        S + "block 1: factor 0 discs_disjoint: expected true or false, found str"),
    "derived 1": (
        NR5, setter(lambda c: blk(c, 3), "derived", 1),
        S + "block 3 derived: expected true or false, found int"),
    "real_weights 1": (
        NR5, setter(lambda c: c["spectrum"], "real_weights", 1),
        S + "spectrum real_weights: expected true or false, found int"),
    # sizes: discs = degree, prec bounded, keys present
    "a disc missing": (
        NR5, _drop(lambda c: factor(c)["discs"], 3),
        S + "block 1: factor 0: 3 discs recorded for a factor of degree 4"),
    "degree 0": (
        NR5, setter(factor, "degree", 0),
        S + "block 1: factor 0 degree: 0 is outside 1..43"),
    "prec 10^6": (
        NR5, setter(factor, "prec", 10 ** 6),
        S + "block 1: factor 0 prec: 1000000 is outside 1..4096"),
    "prec missing": (
        NR5, _drop(factor, "prec"),
        S + "block 1: factor 0: missing 'prec'"),
    "Jordan data not an object": (
        NR5, setter(lambda c: blk(c, 0), "jordan", []),
        S + "block 0 jordan: expected an object, found list"),
    # bounds: rationals >= 0
    "modulus_upper negative": (
        NR5, setter(disc, "modulus_upper", "-0.5"),
        S + "block 1: factor 0: disc 0 modulus_upper: -0.5 is negative"),
    "modulus_upper in exponent notation": (
        NR5, setter(disc, "modulus_upper", "1e5"),
        S + "block 1: factor 0: disc 0 modulus_upper: '1e5' is not a rational 'p' or 'p/q'"),
    "max_other_modulus negative": (
        NR5, setter(lambda c: blk(c, 1), "max_other_modulus", "-1"),
        S + "block 1 max_other_modulus: -1 is negative"),
    "max_other_modulus 1/0": (
        NR5, setter(lambda c: blk(c, 1), "max_other_modulus", "1/0"),
        S + "block 1 max_other_modulus: '1/0' has a zero denominator"),
    "summary max_other_modulus 1/0": (
        NR5, setter(lambda c: c["summary"], "max_other_modulus", "1/0"),
        "summary: max_other_modulus: '1/0' has a zero denominator"),
    # the modular image: p bounded before Miller-Rabin
    "modular prime 10^30": (
        NR5, setter(lambda c: c["spectrum"]["modular_image"], "p", 10 ** 30),
        S + "spectrum modular_image p: 1000000000000000000000000000000 is outside 2..3317044064679887385961980"),
    "zeta image 0": (
        NR5, setter(lambda c: c["spectrum"]["modular_image"], "zeta_image", 0),
        S + "spectrum modular_image zeta_image: 0 is outside 1.."),
    # the subdominant candidate the c1_spectrum values name
    "lambda exact 1": (
        NR5, setter(lam, "exact", 1),
        "claim c1_spectrum: values.lambda.exact: expected true or false, found int"),
    "lambda disc centre 1/0": (
        NR5, setter(lam, "disc", {"centre": ["1/0", "0"], "radius": "0"}),
        "claim c1_spectrum: values.lambda.disc.centre: '1/0' has a zero denominator"),
    # the eigenvector: 42 balls, radii >= 0, its field, the claim's values
    "41 eigenvector balls": (
        DM6, _drop(lambda c: c["regularity"]["eigenvector"]["balls"], 41),
        "claim eigenvector: recorded eigenvector does not have 42 entries"),
    "negative half-width of an eigenvector ball": (
        DM6, setter(lambda c: c["regularity"]["eigenvector"]["balls"][3]["re"], "rad", [-1, -200]),
        "claim eigenvector: ball of v_4 (re): negative radius -1 2^-200"),
    "exponent 10^12 in an eigenvector ball": (
        DM6, setter(lambda c: c["regularity"]["eigenvector"]["balls"][3]["im"], "mid", [1, 10 ** 12]),
        "claim eigenvector: ball of v_4 (im): 1000000000000 is outside -65536..65536"),
    "eigenvector of another field": (
        DM6, setter(lambda c: c["regularity"]["eigenvector"], "M", 12),
        "claim eigenvector: the recorded eigenvector is not in Q(zeta_6)"),
    "eigenvector claim values": (
        DM6, setter(lambda c: claim(c, "eigenvector")["values"], "eigenvalue", "1/3"),
        "claim eigenvector: recorded values"),
    # Condition 5.a: 24 checks, their fields, the quadtree strings
    "23 checks": (
        DM6, _drop(lambda c: c["regularity"]["checks"], 23),
        "claim condition_5a: 23 checks recorded, 24 required"),
    "quadtree symbol 2": (
        DM6, setter(check, "tree", "2"),
        "claim condition_5a: check patch (0,2) x tree: the symbol '2' (position 0) is not one of '01x'"),
    "quadtree too long": (
        DM6, setter(check, "tree", "0" * (MAX_TREE_CHARS + 1)),
        f"claim condition_5a: check patch (0,2) x tree: a string of {MAX_TREE_CHARS + 1} characters exceeds "
        f"the limit {MAX_TREE_CHARS}"),
    "quadtrees too long together": (
        DM6, lambda c: [e.__setitem__("tree", "0" * (MAX_TREES_CHARS // 24 + 1)) for e in c["regularity"]["checks"]],
        f"claim condition_5a: the 24 quadtrees hold {24 * (MAX_TREES_CHARS // 24 + 1)} characters, more than the "
        f"limit {MAX_TREES_CHARS}"),
    "quadtree too deep": (
        DM6, _deep_tree, f"claim condition_5a: patch (0,2) x: the quadtree is deeper than {MAX_TREE_DEPTH}"),
    "recorded depth 41": (
        DM6, setter(check, "depth", MAX_TREE_DEPTH + 1),
        f"claim condition_5a: check patch (0,2) x depth: {MAX_TREE_DEPTH + 1} is outside 0..{MAX_TREE_DEPTH}"),
    "passed 1": (
        DM6, setter(check, "passed", 1),
        "claim condition_5a: check patch (0,2) x passed: expected true or false, found int"),
    "leaves '1'": (
        DM6, setter(check, "leaves", "1"),
        "claim condition_5a: check patch (0,2) x leaves: expected an integer, found str"),
    "patch [0.0, 2]": (
        DM6, setter(check, "patch", [0.0, 2]),
        "claim condition_5a: check patch (0,2) x patch: expected an integer, found float"),
    "coordinate z": (
        DM6, setter(check, "coordinate", "z"),
        "claim condition_5a: check patch (0,2) x coordinate: 'z' is not one of ['x', 'y']"),
    # the fixed-point scale and the initial nets
    "P = 100": (
        DM6, setter(fixed, "P", 100), "claim condition_5a: fixed_point P: 100 is outside 1..64"),
    "P = 0": (
        DM6, setter(fixed, "P", 0), "claim condition_5a: fixed_point P: 0 is outside 1..64"),
    "initial net entry -2^63": (
        DM6, setter(lambda c: net(c)[2], 4, -(1 << 63)),
        "claim condition_5a: initial_nets lo[3] entry (2,4): -9223372036854775808 is outside"),
    "initial net entry 1.5": (
        DM6, setter(lambda c: net(c)[2], 4, 1.5),
        "claim condition_5a: initial_nets lo[3] entry (2,4): expected an integer, found float"),
    "initial net row missing": (
        DM6, _drop(net, 5), "claim condition_5a: initial_nets lo[3]: 5 entries, 6 required"),
    "initial net lo > hi": (
        DM6, _lo_above_hi, "claim condition_5a: initial_nets [3] entry (2,4): lo "),
    "initial nets SHA-256": (
        DM6, setter(fixed, "initial_nets_sha256", "0" * 64),
        "claim condition_5a: initial_nets_sha256 is not the SHA-256 of the recorded initial nets"),
    "condition_5a claim values": (
        DM6, setter(lambda c: claim(c, "condition_5a")["values"], "leaves", 26),
        "claim condition_5a: recorded values"),
}


@pytest.mark.parametrize("what", sorted(CASES))
def test_corrupted_datum_is_named(tmp_path, capsys, what):
    base, edit, expected = CASES[what]
    message = rejection(forged(tmp_path, base, edit), capsys)
    assert message.startswith(expected), message


def test_genuine_bases_verify(tmp_path, capsys):
    """The controls: the copies of the two bases, unchanged but re-hashed, verify."""
    for base in (NR5, DM6):
        code, out = verify(forged(tmp_path, base, lambda c: None), capsys)
        assert code == 0 and "1 of 1 certificates verified" in out and ": certified" in out, out


def test_honest_inconclusive_and_not_proven_certificates_verify(tmp_path, capsys):
    """Condition 5.a that does not pass within the depth cap replays as 'inconclusive' (not False),
    as the producer records it."""
    out_dir = tmp_path / "out"
    assert main(["--scheme", "deng-ma", "--N", "6", "--max-depth", "0", "--out", str(out_dir)]) == 0
    capsys.readouterr()
    path = out_dir / "deng-ma" / "N006.json"
    content = json.loads(path.read_text())["certificate"]
    assert claim(content, "condition_5a")["result"] == "inconclusive"          # the cap: no disproof
    assert content["summary"]["regularity"]["route"] == "jacobian"             # regular by the other route
    code, out = verify(path, capsys)
    assert code == 0 and ": certified" in out, out


# ------------------------------------------------------------------ the review's forgery (N = 6)
GAMMA = (r'^gamma = \{.*$', 'gamma = { default = "(-1)^(j-1)/4", "1" = "81/256 + 1/4", '
                            '"2" = "-9/256 - 1/4", "N" = "-9/256 + (-1)^(N-1)/4" }')


@pytest.fixture(scope="module")
def divergent(tmp_path_factory):
    """The honest certificate of Novara-Romani with gamma_{2j} += (-1)^(j-1)/4 at N = 6 (divergent:
    an eigenvalue about 1.863 at nu = 3)."""
    root = tmp_path_factory.mktemp("divergent")
    scheme = write_variant(root, "novara-romani", [GAMMA])
    assert main(["--scheme", str(scheme), "--N", "6", "--out", str(root / "out")]) == 1
    doc = json.loads((root / "out" / "variant" / "N006.json").read_text())
    assert doc["certificate"]["summary"]["convergence"] is False
    return doc


def _dressed_as_certified(doc):
    """The forgery: the Smith disc of the eigenvalue ~1.863 (block 3) gets radius -7 2^-2, is marked
    not real, its modulus_upper and the block's max_other_modulus are lowered to 0.125 (what the
    negative radius makes |z| + rho), the spectral claims say proven, the summary certified.  The
    gamma shift changes only C_{N/2}, so block 1, the eigenvector and Condition 5.a are genuine
    Novara-Romani N = 6's, copied with their claims."""
    donor = json.loads(_genuine_text("novara-romani", 6))["certificate"]
    c = doc["certificate"]
    b = blk(c, 3)
    d = max(b["factors"][0]["discs"], key=lambda d: Fraction(d["modulus_upper"]))
    assert Fraction(d["modulus_upper"]) > Fraction(18, 10)
    d["radius"] = {"mid": [-7, -2], "rad": [0, 0], "decimal": "-1.75"}
    d.update(real_proven=False, modulus_upper="0.125")
    b["max_other_modulus"] = "0.125"
    c["regularity"] = copy.deepcopy(donor["regularity"])
    c["jacobian"] = copy.deepcopy(donor["jacobian"])
    c["claims"] = [copy.deepcopy(claim(donor, x["name"])) if x["name"] in ("eigenvector", "condition_5a",
                                                                          "jacobian", "regularity") else x
                   for x in c["claims"]]
    for name in ("convergence", "c1_spectrum", "bounded_curvature_spectrum"):
        claim(c, name).update(result=True, reason="")
    claim(c, "condition4_vs_spectrum")["values"]["per_nu"]["3"]["spectral_bound"] = True
    s = c["summary"]
    s.update(convergence=True, c1_spectrum=True, bounded_curvature_spectrum=True, c1=True, bounded_curvature=True,
             certified=True, reason="", regularity=copy.deepcopy(donor["summary"]["regularity"]))
    s["max_other_modulus"] = max((x["max_other_modulus"] for x in c["spectrum"]["blocks"]), key=Fraction)
    return doc


def test_honest_divergent_certificate_verifies(divergent, tmp_path, capsys):
    code, out = verify(write(copy.deepcopy(divergent), tmp_path), capsys)
    assert code == 0 and "NOT certified" in out, out


def test_negative_radius_forgery_is_rejected(divergent, tmp_path, capsys):
    path = write(_dressed_as_certified(copy.deepcopy(divergent)), tmp_path)
    assert rejection(path, capsys) == S + "block 3: factor 0: disc 2 radius: negative radius -7 2^-2"


def test_negative_radius_forgery_second_line_of_defence(divergent, tmp_path, capsys, monkeypatch):
    """With the decoder's sign test switched off, the Smith test refuses the negative radius itself;
    with that switched off too (the radius read through its square, as before the fix), the forgery is
    complete: it verifies as certified.  So the forgery differs from a certificate the old checker
    accepted only where the new checks look."""
    path = write(_dressed_as_certified(copy.deepcopy(divergent)), tmp_path)

    def parts(obj, what, nonnegative=False):
        return decode.ball_parts(obj, what)
    monkeypatch.setattr(rs, "ball_parts", parts)
    assert rejection(path, capsys) == S + "block 3: factor 0: disc 2: negative radius -7/4"

    smith = rs._smith_failure
    monkeypatch.setattr(rs, "_smith_failure", lambda f, discs, prec: smith(f, [(x, y, abs(r)) for x, y, r in discs],
                                                                          prec))
    code, out = verify(path, capsys)
    assert code == 0 and ": certified" in out, out
