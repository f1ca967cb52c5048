"""The decision rules: which claims a certificate holds, what a claim's result may be, and how
proven claims become the properties of the limit surface (README, "What is proven").

Written once, here, and used by the producer (:mod:`certify.certificate`) and the checker.

Verdicts: True (proven), False (disproven), or a word: "not proven" (the method does not
apply or its sufficient test failed) and "inconclusive" (a cap was hit).  Only a result that is
exactly True counts as proven.

>>> sorted(required_claims(5))[:4]
['1.a', '2.a', '3.a', '4.a']
>>> properties({name: True for name in required_claims(5)})["certified"]
True
"""

__all__ = ["tri", "convergence_verdict", "c1_spectrum_verdict", "required_eta_indices", "bounded_curvature_verdict",
           "VERDICTS", "TABLE3", "SPECTRAL", "REGULARITY", "REPLAY_ORDER", "condition_names", "required_claims",
           "regularity_hypotheses", "jacobian_hypotheses", "regularity_skipped", "regularity_verdict", "properties", "certified_from", "gating_claims",
           "first_unproven", "summary_reason"]

VERDICTS = (True, False, "not proven", "inconclusive")
TABLE3 = ("1", "2", "3", "4")
SPECTRAL = ("block_spectra", "eigenvector_1", "convergence", "c1_spectrum", "geometric_multiplicity_half",
            "bounded_curvature_spectrum", "eta_multiplicity", "jordan_eta", "condition4_vs_spectrum")
REGULARITY = ("eigenvector", "condition_5a", "jacobian", "regularity")
OTHER = ("symmetry", "real_weights")
REPLAY_ORDER = ("table3", "symmetry", "real_weights") + SPECTRAL + REGULARITY   # dependency order


def tri(disproven, undecided):
    """False if disproven, else "inconclusive" if undecided, else True."""
    return False if disproven else ("inconclusive" if undecided else True)


def convergence_verdict(one_simple, below_one, constant_eigenvector, structure):
    """Section 5.1 (Zorin 1997): 1 is a simple eigenvalue, of block 0 only (``one_simple``), the
    constant vector is its eigenvector (``constant_eigenvector``: every row of S-hat_0 sums to 1),
    and every other eigenvalue has modulus < 1 (``below_one``: True / False / None per eigenvalue);
    ``structure``: every block's spectrum is fully resolved."""
    return tri(not one_simple or False in below_one or not constant_eigenvector,
               None in below_one or not structure)


def c1_spectrum_verdict(problems, undecided, dominance, structure, convergence):
    """(5.1): a real positive subdominant lambda, simple in blocks 1 and N-1 (``problems``: the
    disproven parts, ``undecided``: the unproven ones), strictly dominating every other eigenvalue but 1
    (``dominance``: True / False / None per eigenvalue), given convergence."""
    return tri(bool(problems) or False in dominance or convergence is False,
               bool(undecided) or None in dominance or not structure or convergence is not True)


def required_eta_indices(N):
    """The Fourier indices that must carry eta = 1/4: {0, 2, N-2} (Section 5.1), {0} for N = 3 (Remark 5.4)."""
    return {0} if N == 3 else {0, 2 % N, (N - 2) % N}


def bounded_curvature_verdict(N, c1_spectrum, lambda_half, lambda_found, eta_indices, eta_multiplicity, below_quarter):
    """The necessary spectral conditions for bounded curvature (Section 5.1, Peters-Reif): the C1
    spectrum with lambda exactly 1/2 (``lambda_half``; ``lambda_found``: a subdominant candidate was
    identified), eta = 1/4 at the :func:`required_eta_indices` with multiplicity >= 3 (N >= 4), and every
    eigenvalue other than 1, lambda, 1/4 of modulus < 1/4 (``below_quarter``: True / False / None each)."""
    disproven = (c1_spectrum is False or (not lambda_half and lambda_found)
                 or not required_eta_indices(N) <= set(eta_indices) or (N >= 4 and eta_multiplicity < 3)
                 or False in below_quarter)
    undecided = c1_spectrum not in (True, False) or (not lambda_half and not lambda_found) or None in below_quarter
    return tri(disproven, undecided)


def condition_names(N):
    """The names of Table 3's conditions at valence N: 1.a-4.a (N >= 5), 1.b-4.b (N = 3)."""
    return [f"{number}.{'b' if N == 3 else 'a'}" for number in TABLE3]


def required_claims(N):
    """Every claim a certificate of valence N holds, by name (no more, no fewer)."""
    return set(condition_names(N)) | set(OTHER) | set(SPECTRAL) | set(REGULARITY)


def regularity_hypotheses(N):
    """The claims of the Condition 5.a route to a regular characteristic map (Remark 5.3), in
    dependency order: Table 3's Conditions 1-3 (exact; Condition 4's purpose, the eigenvalue bound, is
    proven directly in ``bounded_curvature_spectrum``), the subdominant eigenvalue exactly 1/2 with
    geometric multiplicity 1 in blocks 1 and N-1 (``geometric_multiplicity_half``: the characteristic
    mesh is the eigenvector of 1/2), that eigenvector, Condition 5.a on all 24 checks, and exact
    reflection symmetry (the u-direction test proves regularity only for symmetric rules).  Both routes
    also need real weights (``real_weights``): the characteristic map is the real and imaginary part of
    the eigenvector of block 1, a pair of eigenvectors of the subdivision matrix only when that matrix
    is real (Reif 1995; Peters-Reif 2008, Def. 5.4)."""
    return condition_names(N)[:3] + ["real_weights", "geometric_multiplicity_half", "eigenvector", "condition_5a",
                                     "symmetry"]


def jacobian_hypotheses(N):
    """The claims of the direct route (docs/derivative-enclosure.md): lambda = 1/2 with geometric
    multiplicity 1, its eigenvector, and ``jacobian``: det(f_u, f_v) > 0 on every patch of the ring,
    proven from interval enclosures of the derivatives of the 4-point limit, with winding number 1.
    No reflection symmetry and no Table 3 condition is needed; real weights are (as for the other route)."""
    return ["real_weights", "geometric_multiplicity_half", "eigenvector", "jacobian"]


_WHY = {"real_weights": "the weights are not proven real (the characteristic map needs a real subdivision matrix)",
        "geometric_multiplicity_half": "the subdominant eigenvalue is not exactly 1/2 with geometric multiplicity 1 "
                                       "(the characteristic mesh is computed for 1/2 only)",
        "eigenvector": "no characteristic mesh (the eigenvector of 1/2 is not proven)",
        "condition_5a": "Condition 5.a is not verified",
        "jacobian": "the interval Jacobian is not proven positive",
        "symmetry": "the rules are not reflection-symmetric (the u-direction test of Remark 5.3 needs symmetry)"}


def regularity_skipped(results):
    """The reason the characteristic map is not examined, or "": when the spectrum already rules C1
    out (``convergence`` or ``c1_spectrum`` disproven), the claims ``eigenvector``, ``condition_5a``
    and ``jacobian`` are "not proven" with this reason."""
    for name in ("convergence", "c1_spectrum"):
        if results.get(name) is False:
            return f"skipped: {name} does not hold, so C1 is ruled out by the spectrum"
    return ""


def _why(name):
    return _WHY.get(name, f"Condition {name} of Table 3 does not hold")


def regularity_verdict(results, N):
    """(result, values, reason) of the claim ``regularity``: True iff every hypothesis of one route,
    :func:`regularity_hypotheses` (Condition 5.a) or :func:`jacobian_hypotheses` (direct), is proven;
    else "not proven" naming the first missing hypothesis of each route.  ``values``: per hypothesis
    whether it is proven, and ``route``: "condition_5a", "jacobian", "both" or "none"."""
    names = regularity_hypotheses(N) + [n for n in jacobian_hypotheses(N) if n not in regularity_hypotheses(N)]
    values = {name: results.get(name) is True for name in names}
    a = [n for n in regularity_hypotheses(N) if not values[n]]
    b = [n for n in jacobian_hypotheses(N) if not values[n]]
    route = "both" if not a and not b else "condition_5a" if not a else "jacobian" if not b else "none"
    values["route"] = route
    if route != "none":
        how = {"both": "Condition 5.a (with Conditions 1-3 and reflection symmetry, Remark 5.3) and the interval "
                       "Jacobian", "condition_5a": "Condition 5.a (with Conditions 1-3 and reflection symmetry, "
                       "Remark 5.3)", "jacobian": "the interval Jacobian (det > 0 on every patch, winding number 1)"}
        return True, values, (f"lambda = 1/2 with its eigenvector; regular by {how[route]}; injective with the "
                              "Fourier indices 1, N-1 (Peters-Reif 2008, Thm 5.25)")
    return "not proven", values, f"Condition 5.a route: {_why(a[0])}; direct route: {_why(b[0])}"


def properties(results):
    """{"convergence", "c1", "bounded_curvature", "certified"} from claim results by name.

    1. convergence: the claim ``convergence`` (Section 5.1);
    2. C1: convergence, the C1 spectrum (``c1_spectrum``) and a regular characteristic map
       (``regularity``, which the producer and checker grant only for lambda = 1/2, the
       eigenvector of :mod:`certify.model.linalg`);
    3. bounded curvature (the necessary spectral conditions): C1 and ``bounded_curvature_spectrum``;
    4. certified = bounded curvature.
    """
    def proven(name):
        return results.get(name) is True
    conv = proven("convergence")
    c1 = conv and proven("c1_spectrum") and proven("regularity")
    curvature = c1 and proven("bounded_curvature_spectrum")
    return {"convergence": conv, "c1": c1, "bounded_curvature": curvature, "certified": curvature}


def gating_claims(N):
    """The claims "certified" rests on, in dependency order (Table 3 -> spectrum -> lambda = 1/2 ->
    eigenvector -> regularity, whose reason names what each route lacks): the first of them that is not
    proven is the reason a certificate is not certified."""
    return (condition_names(N)[:3] + ["convergence", "c1_spectrum", "bounded_curvature_spectrum",
                                      "geometric_multiplicity_half", "eigenvector", "regularity"])


def first_unproven(results, N):
    """The name of the first claim of :func:`gating_claims` whose result is not True, or None."""
    return next((name for name in gating_claims(N) if results.get(name) is not True), None)


def summary_reason(results, reasons, N):
    """The summary's one-line reason: "" when certified, else the first unproven gating claim
    (:func:`first_unproven`) with its own reason (``reasons``: claim name -> reason), and for
    ``regularity`` the reasons of both routes' tests (``condition_5a``, ``jacobian``) after it."""
    first = first_unproven(results, N)
    if first is None:
        return ""
    reason = f"{first}: {reasons[first]}"
    if first == "regularity":
        reason += "".join(f" [{name}: {reasons[name]}]" for name in ("condition_5a", "jacobian"))
    return reason


def certified_from(results):
    """(C1, certified) from claim results by name: what the summary may say."""
    p = properties(results)
    return p["c1"], p["certified"]
