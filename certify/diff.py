"""``certify diff OLD NEW``: what changed between two certificates, or two archives, per valence.

OLD and NEW are two certificate files (compared with each other) or two folders (searched
recursively for ``NXXX.json``; certificates are matched by (scheme name, N) read from their
content, and a pair (scheme, N) found twice on one side is bad input).  Each file is read with
:func:`certify.check.envelope.read_envelope`, which checks its size, JSON, schema and content
hash.  **The diff does not replay the claims**: it compares what the files record.  Whether a
certificate is correct is decided by ``certify verify``, which replays it.

Per valence it reports, old -> new:

- the **weights** that differ (family, index j, the paper's name
  :func:`certify.model.scheme.weight_label`): compared exactly, as elements of Q(zeta_L) with L
  the lcm of both fields' M (so a weight that is only re-encoded in a larger field is no
  change); shown as recorded, a rational ``"p/q"``, a cyclotomic number as its recorded
  ``approx`` plus ``(exact in Q(zeta_M))``; and the scheme definition's ``sha256``;
- the **claims** whose ``result`` changed (name, old -> new, the new ``reason``); a claim on one
  side only is ``absent`` on the other;
- the **figures** (:data:`FIGURES`): the summary's subdominant eigenvalue and its multiplicity, the
  bound on the rest (``max_other_modulus``), the multiplicity of 1/4, Condition 5.a depth and
  leaves, the field M, the tool version, the ``max_depth`` option, the reconstructed families
  (and the scheme name and N, which differ only when two files are compared);
- the **status** ("certified" or "not certified: <reason>");
- valences present on one side only.

A valence **regressed** if it is certified in OLD and not certified, or missing, in NEW;
``certify diff`` exits 1 if any valence regressed, 0 otherwise (also when something changed or
improved), 2 for bad input (one line on stderr).

Text (:meth:`DiffResult.text`): one block per scheme whose valences changed, with one line per
changed item *in kind* -- a weight by family and index (j for j <= 3 or j <= N/2, else N-k, so
the weight of an override "N-1" is one item at every N), a claim with its old and new result, a
figure, the sha256, the status -- naming the valences where it changed; a label or value that is
the same at all of them is shown once, otherwise the first and the last valence's (so one edited
weight across N = 3..50 is about 20 lines).  ``verbose`` (``-v``): one block per valence with
every value and every reason uncut.  Unchanged valences are summed up on one line, valences
present on one side only get one line each per scheme and status, and a last line counts.

JSON (:meth:`DiffResult.as_dict`, :meth:`DiffResult.to_json`), schema ``certify-diff/1``::

    {"format": "certify-diff/1",
     "old": {"path": str, "certificates": int}, "new": {...},
     "regressed": bool,
     "counts": {"valences", "changed", "unchanged", "regressed", "only_old", "only_new": int},
     "valences": [                      # every valence of either side, sorted by (scheme, N)
       {"scheme": str, "N": int, "presence": "both" | "old" | "new",
        "old_file": str | null, "new_file": str | null,
        "changed": bool, "regressed": bool,
        "content_identical": bool | null,     # equal content_sha256 (null: one side only)
        "old_status": {"certified": bool, "reason": str, "text": str} | null, "new_status": ...,
        "weights": [{"family": str, "j": int, "label": str, "old": enc | null, "new": enc | null,
                     "old_text": str, "new_text": str}],    # enc: the recorded exact encoding
        "scheme_sha256": {"old": str, "new": str} | null,    # null: unchanged
        "claims": [{"name": str, "old": result | null, "new": result | null, "reason": str}],
        "figures": [{"key": str, "label": str, "old": value | null, "new": value | null}],
        "status": {"old": str, "new": str} | null}]}         # null: unchanged

``null`` stands for a side where the item is absent; a valence on one side only has empty lists.
Any incompatible change of this structure comes with a new ``format``.
"""

import json
import sys
from dataclasses import dataclass, field as dataclass_field
from fractions import Fraction
from pathlib import Path

from .check.decode import array, boolean, exact_coeffs, integer, mapping, string
from .check.errors import CheckFailure
from .model.canonical import content_hash
from .model.field import field
from .model.numtheory import lcm
from .model.expr import MAX_CONDUCTOR
from .model.scheme import FAMILIES, weight_label
from .report import InputError, OneLineParser, certificate_files, read_document, status_text

__all__ = ["FORMAT", "FIGURES", "Change", "ValenceDiff", "DiffResult", "diff_paths", "diff_contents",
           "diff_main", "InputError"]

FORMAT = "certify-diff/1"
# (key, label, path in the content): the figures compared, in the order shown.
FIGURES = (
    ("scheme", "scheme name", ("scheme", "name")),
    ("N", "N", ("N",)),
    ("subdominant", "subdominant eigenvalue", ("summary", "subdominant")),
    ("subdominant_multiplicity", "its multiplicity", ("summary", "subdominant_multiplicity")),
    ("max_other_modulus", "bound on the rest", ("summary", "max_other_modulus")),
    ("eta_multiplicity", "multiplicity of 1/4", ("summary", "eta_multiplicity")),
    ("condition_5a_depth", "Condition 5.a depth", ("summary", "regularity", "max_depth")),
    ("condition_5a_leaves", "Condition 5.a leaves", ("summary", "regularity", "leaves")),
    ("field_M", "field M", ("field", "M")),
    ("tool_version", "tool version", ("tool", "version")),
    ("max_depth_option", "max_depth option", ("options", "max_depth")),
    ("reconstructed", "reconstructed weights", ("weights", "reconstructed")),
)
MAX_EMBED = MAX_CONDUCTOR   # largest lcm(M_old, M_new) in which two weights are compared as numbers
_REASON_CHARS = 100    # a reason is cut to this many characters in the grouped text
_SHOW_CHARS = 200      # any shown value is cut to this many characters


# ---------------------------------------------------------------- reading one certificate

@dataclass
class _View:
    """The validated parts of one certificate's content that the diff compares."""

    where: str
    scheme: str
    N: int
    sha256: str
    content_sha256: str
    weights: dict      # family -> [(recorded encoding, (M, [Fraction]))]
    claims: dict       # name -> (result, reason), in recorded order
    certified: bool
    reason: str
    figures: dict      # key -> recorded value (None if absent)

    @property
    def status(self):
        status = {"certified": self.certified, "reason": self.reason}
        return {**status, "text": status_text(status)}


def _lookup(content, keys):
    value = content
    for key in keys:
        if not isinstance(value, dict) or key not in value:
            return None
        value = value[key]
    return value


def _claims(recorded):
    claims = {}
    for i, claim in enumerate(array(recorded, "claims")):
        mapping(claim, f"claims[{i}]", ("name", "result"))
        name = string(claim["name"], f"claims[{i}].name", max_len=200)
        if name in claims:
            raise CheckFailure(f"claims: {name!r} recorded twice")
        claims[name] = (claim["result"], claim.get("reason", ""))
    return claims


def _view(content, where, content_sha256=None):
    """The validated view of a certificate's content; InputError naming where (the file)."""
    try:
        mapping(content, "certificate", ("scheme", "N", "weights", "claims", "summary"))
        scheme = mapping(content["scheme"], "scheme", ("name", "sha256"))
        recorded = mapping(content["weights"], "weights", FAMILIES)
        weights = decoded_weights(recorded)
        summary = mapping(content["summary"], "summary", ("certified", "reason"))
        return _View(where=where,
                     scheme=string(scheme["name"], "scheme.name", max_len=200),
                     N=integer(content["N"], "N", 1),
                     sha256=string(scheme["sha256"], "scheme.sha256", max_len=200),
                     content_sha256=content_sha256 or content_hash(content),
                     weights=weights, claims=_claims(content["claims"]),
                     certified=boolean(summary["certified"], "summary.certified"),
                     reason=string(summary["reason"], "summary.reason"),
                     figures={key: _lookup(content, keys) for key, _, keys in FIGURES})
    except CheckFailure as exc:
        raise InputError(f"{where}: {exc}") from None


def _read_view(path):
    doc = read_document(path)
    return _view(doc["certificate"], str(path), doc["content_sha256"])


# ---------------------------------------------------------------- comparing

def _same_json(a, b):
    """Equal as JSON values (so true != 1)."""
    return json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


def _embedded(M, coeffs, L):
    """sum_k c_k zeta_M^k as an element of Q(zeta_L) (M | L), via zeta_M = zeta_L^(L/M)."""
    step = L // M
    spread = [Fraction(0)] * (step * (len(coeffs) - 1) + 1) if coeffs else []
    for k, c in enumerate(coeffs):
        spread[k * step] = c
    return field(L).element(spread)


def _same_number(a, b):
    """Whether two decoded exact numbers (M, coeffs) are equal, exactly.

    >>> _same_number((1, [Fraction(1, 2)]), (4, [Fraction(1, 2), Fraction(0)]))
    True
    >>> _same_number((3, [Fraction(0), Fraction(1)]), (6, [Fraction(-1), Fraction(1)]))   # zeta_3 = zeta_6 - 1
    True
    """
    (Ma, ca), (Mb, cb) = a, b
    if Ma == Mb and ca == cb:
        return True
    L = lcm(Ma, Mb)
    if L > MAX_EMBED:
        return Ma == Mb and ca == cb   # not embedded: compared as recorded (equal encodings only)
    return _embedded(Ma, ca, L) == _embedded(Mb, cb, L)


def _show(value):
    """A recorded value for people: a string as it is, anything else as compact JSON; 'absent' for None."""
    if value is None:
        return "absent"
    text = value if isinstance(value, str) else json.dumps(value, separators=(",", ":"))
    return text if len(text) <= _SHOW_CHARS else text[:_SHOW_CHARS - 3] + "..."


def _show_weight(encoding):
    """'p/q' as recorded, or '<approx> (exact in Q(zeta_M))'."""
    if encoding is None or isinstance(encoding, str):
        return _show(encoding)
    approx = encoding.get("approx")
    return f"{_show(approx) if isinstance(approx, str) else '?'} (exact in Q(zeta_{encoding['M']}))"


def _show_result(result):
    if isinstance(result, bool):
        return "true" if result else "false"
    return _show(result)


def _index_kind(j, N):
    """j for j <= 3 and the first half of the indices, else 'N-k' (so the indices of the overrides
    "1", "2", "3", "N-1", "N" are each one kind at every N >= 5).

    >>> [_index_kind(j, 5) for j in range(1, 6)], _index_kind(4, 8), _index_kind(49, 50)
    (['1', '2', '3', 'N-1', 'N'], '4', 'N-1')
    """
    return str(j) if j <= 3 or 2 * j <= N else ("N" if j == N else f"N-{N - j}")


@dataclass
class Change:
    """One changed item of a valence: section 'weight', 'scheme', 'claim', 'figure' or 'status'."""

    section: str
    key: str           # stable id within the section: 'gamma[3]', 'sha256', '1.a', 'max_other_modulus'
    label: str         # for people
    old: object        # recorded value, None where absent
    new: object
    old_text: str
    new_text: str
    note: str = ""     # claims: the new reason
    kind: tuple = ()   # what groups valences in the text
    index: tuple = ()  # weights: (family, j)

    def line(self):
        return f"{self.old_text} -> {self.new_text}"


def decoded_weights(recorded, where="weights"):
    """{family: [(recorded encoding, (M, [Fraction]))]} of a certificate's recorded weights (validated)."""
    return {f: [(w, exact_coeffs(w, f"{where}.{f}[{j}]")) for j, w in enumerate(array(recorded[f], f"{where}.{f}"),
                                                                               start=1)]
            for f in FAMILIES}


def weight_changes(old_weights, new_weights, N):
    """The weights that differ as numbers (:func:`_same_number`), as Change items; arguments as returned
    by :func:`decoded_weights`."""
    changes = []
    for family in FAMILIES:
        a, b = old_weights[family], new_weights[family]
        for j in range(1, max(len(a), len(b)) + 1):
            wa = a[j - 1] if j <= len(a) else None
            wb = b[j - 1] if j <= len(b) else None
            if wa is not None and wb is not None and _same_number(wa[1], wb[1]):
                continue
            ea, eb = (wa[0] if wa else None), (wb[0] if wb else None)
            changes.append(Change("weight", f"{family}[{j}]", weight_label(family, j), ea, eb,
                                  _show_weight(ea), _show_weight(eb),
                                  kind=("weight", family, _index_kind(j, N)), index=(family, j)))
    return changes


def _claim_changes(old, new):
    changes = []
    for name in list(old.claims) + [n for n in new.claims if n not in old.claims]:
        ra = old.claims[name][0] if name in old.claims else None
        rb, reason = new.claims[name] if name in new.claims else (None, "")
        if (name in old.claims) == (name in new.claims) and _same_json(ra, rb):
            continue
        changes.append(Change("claim", name, name, ra, rb, _show_result(ra), _show_result(rb),
                              note=reason if isinstance(reason, str) else _show(reason),
                              kind=("claim", name, _show_result(ra), _show_result(rb))))
    return changes


def _figure_changes(old, new):
    return [Change("figure", key, label, old.figures[key], new.figures[key],
                   _show(old.figures[key]), _show(new.figures[key]), kind=("figure", key))
            for key, label, _ in FIGURES if not _same_json(old.figures[key], new.figures[key])]


def _compare(old, new):
    """The changes from view old to view new, in the order shown: weights, sha256, claims, figures, status."""
    changes = weight_changes(old.weights, new.weights, new.N)
    if old.sha256 != new.sha256:
        changes.append(Change("scheme", "sha256", "sha256", old.sha256, new.sha256,
                              old.sha256[:12], new.sha256[:12], kind=("scheme", "sha256")))
    changes += _claim_changes(old, new) + _figure_changes(old, new)
    so, sn = old.status, new.status
    if (so["certified"], so["reason"]) != (sn["certified"], sn["reason"]):
        changes.append(Change("status", "status", "", so["text"], sn["text"], so["text"], sn["text"],
                              kind=("status", so["certified"], sn["certified"])))
    return changes


@dataclass
class ValenceDiff:
    """The comparison of one (scheme, N): both sides, or one side only (the other is None)."""

    scheme: str
    N: int
    old: _View = None
    new: _View = None
    changes: list = dataclass_field(default_factory=list)

    @property
    def presence(self):
        return "both" if self.old and self.new else ("old" if self.old else "new")

    @property
    def changed(self):
        return bool(self.changes) or self.presence != "both"

    @property
    def regressed(self):
        """Certified in OLD, and not certified or missing in NEW."""
        return bool(self.old and self.old.certified and not (self.new and self.new.certified))

    @property
    def content_identical(self):
        return self.old.content_sha256 == self.new.content_sha256 if self.presence == "both" else None

    def section(self, name):
        return [c for c in self.changes if c.section == name]

    def as_dict(self):
        one = {"scheme": self.section("scheme"), "status": self.section("status")}
        return {
            "scheme": self.scheme, "N": self.N, "presence": self.presence,
            "old_file": self.old.where if self.old else None, "new_file": self.new.where if self.new else None,
            "changed": self.changed, "regressed": self.regressed, "content_identical": self.content_identical,
            "old_status": self.old.status if self.old else None, "new_status": self.new.status if self.new else None,
            "weights": [{"family": c.index[0], "j": c.index[1], "label": c.label,
                         "old": c.old, "new": c.new, "old_text": c.old_text, "new_text": c.new_text}
                        for c in self.section("weight")],
            "scheme_sha256": {"old": one["scheme"][0].old, "new": one["scheme"][0].new} if one["scheme"] else None,
            "claims": [{"name": c.key, "old": c.old, "new": c.new, "reason": c.note} for c in self.section("claim")],
            "figures": [{"key": c.key, "label": c.label, "old": c.old, "new": c.new} for c in self.section("figure")],
            "status": {"old": one["status"][0].old, "new": one["status"][0].new} if one["status"] else None,
        }


def diff_contents(old_content, new_content, old_file="OLD", new_file="NEW"):
    """The :class:`ValenceDiff` of two certificate contents (the ``"certificate"`` objects).

    Compares what is recorded; nothing is replayed (``certify verify`` replays).  Raises InputError
    naming old_file / new_file for a content that lacks a compared field or has one of the wrong type.
    """
    old, new = _view(old_content, old_file), _view(new_content, new_file)
    return ValenceDiff(new.scheme, new.N, old, new, _compare(old, new))


# ---------------------------------------------------------------- two paths

def _side(path, label):
    """(scheme, N) -> view for every certificate at path; InputError on a duplicate pair."""
    views = {}
    for file in certificate_files(path):
        view = _read_view(file)
        key = (view.scheme, view.N)
        if key in views:
            raise InputError(f"{label}: {view.scheme} N={view.N} is certified twice: "
                             f"{views[key].where} and {file}")
        views[key] = view
    return views


def diff_paths(old, new):
    """The :class:`DiffResult` of two certificate files, or of two folders (matched by (scheme, N)).

    Reads hash-checked files and compares what they record; it does not replay them
    (``certify verify`` does).  Raises InputError (one line, naming the path) for a missing path,
    a file against a folder, an unreadable or corrupt certificate, or a folder without certificates.
    """
    old, new = Path(old), Path(new)
    for label, path in (("OLD", old), ("NEW", new)):
        if not path.exists():
            raise InputError(f"{label} {path}: no such file or folder")
    if old.is_dir() != new.is_dir():
        raise InputError(f"OLD {old} is a {'folder' if old.is_dir() else 'file'} and NEW {new} is a "
                         f"{'folder' if new.is_dir() else 'file'}: give two files or two folders")
    if not old.is_dir():
        a, b = _read_view(old), _read_view(new)
        return DiffResult(str(old), str(new), 1, 1, [ValenceDiff(b.scheme, b.N, a, b, _compare(a, b))])
    sides = _side(old, "OLD"), _side(new, "NEW")
    valences = []
    for key in sorted(set(sides[0]) | set(sides[1])):
        a, b = sides[0].get(key), sides[1].get(key)
        valences.append(ValenceDiff(*key, a, b, _compare(a, b) if a and b else []))
    return DiffResult(str(old), str(new), len(sides[0]), len(sides[1]), valences)


# ---------------------------------------------------------------- the result and its text

def _valence_list(Ns):
    """'5..9, 12' from [5, 6, 7, 8, 9, 12]; '6..50 even' for every even N from 6 to 50.

    >>> _valence_list([5, 6, 7, 8, 9, 12]), _valence_list([3, 5]), _valence_list(range(7, 50, 2))
    ('5..9, 12', '3, 5', '7..49 odd')
    """
    Ns, parts, i = sorted(Ns), [], 0
    if len(Ns) >= 4 and all(b - a == 2 for a, b in zip(Ns, Ns[1:])):
        return f"{Ns[0]}..{Ns[-1]} {'even' if Ns[0] % 2 == 0 else 'odd'}"
    while i < len(Ns):
        k = i
        while k + 1 < len(Ns) and Ns[k + 1] == Ns[k] + 1:
            k += 1
        parts.append(str(Ns[i]) if k == i else (f"{Ns[i]}, {Ns[k]}" if k == i + 1 else f"{Ns[i]}..{Ns[k]}"))
        i = k + 1
    return ", ".join(parts)


def _count(n, noun):
    return f"{n} {noun}" + ("" if n == 1 else "s")


def _cut(text, limit):
    return text if limit is None or len(text) <= limit else text[:limit - 3] + "..."


_SECTIONS = ("weight", "scheme", "claim", "figure", "status")


def _merged_line(pairs, limit):
    """(section, label, value) of one kind of change over the valences where it occurs.

    pairs: [(ValenceDiff, Change)] sorted by N.  A label or value that is the same at every
    valence is shown once, otherwise the first and the last valence's are shown.
    """
    (first_vd, first), (last_vd, last) = pairs[0], pairs[-1]
    changes = [c for _, c in pairs]
    label = first.label if len({c.label for c in changes}) == 1 else f"{first.label} .. {last.label}"
    if len({(c.old_text, c.new_text) for c in changes}) == 1:
        value = first.line()
    else:
        value = f"{first.line()} (N={first_vd.N}) .. {last.line()} (N={last_vd.N})"
    noted = [(vd.N, c.note) for vd, c in pairs if c.note]
    if noted:
        differs = len({c.note for c in changes}) > 1
        value += ": " + _cut(noted[0][1], limit) + (f" (at N={noted[0][0]}; differs by N)" if differs else "")
    return first.section, label, value


def _block(head, members, limit):
    """A text block: head, then one line per kind of change of members (ValenceDiffs sorted by N),
    with the valences where it occurs when members are more than one."""
    kinds = {}
    for vd in members:
        for position, change in enumerate(vd.changes):
            kinds.setdefault(change.kind, []).append((vd, change, position))
    ordered = sorted(kinds.values(), key=lambda group: (_SECTIONS.index(group[0][1].section), group[0][2]))
    rows = []
    for group in ordered:
        section, label, value = _merged_line([(vd, c) for vd, c, _ in group], limit)
        where = f"N = {_valence_list([vd.N for vd, _, _ in group])}" if len(members) > 1 else ""
        rows.append((section, label, where, value))
    width = [max(len(row[k]) for row in rows) for k in (1, 2)]
    return [head] + [f"  {section:<7} {label:<{width[0]}}  " + (f"{where:<{width[1]}}  " if width[1] else "") + value
                     for section, label, where, value in rows]


def _scheme_block(scheme, members, limit):
    """The block of the changed valences of one scheme (one line per kind of change)."""
    head = f"{scheme}: {_count(len(members), 'valence')} changed (N = {_valence_list([v.N for v in members])})"
    regressed = [v.N for v in members if v.regressed]
    if regressed:
        head += f"; REGRESSED at N = {_valence_list(regressed)}"
    return _block(head, members, limit)


def _valence_block(vd, limit):
    return _block(f"{vd.scheme} N = {vd.N}" + ("  REGRESSED" if vd.regressed else ""), [vd], limit)


@dataclass
class DiffResult:
    """The diff of two paths: every valence of either side (:class:`ValenceDiff`), sorted by (scheme, N)."""

    old: str
    new: str
    old_count: int
    new_count: int
    valences: list

    @property
    def regressed(self):
        return any(v.regressed for v in self.valences)

    def counts(self):
        both = [v for v in self.valences if v.presence == "both"]
        return {"valences": len(self.valences),
                "changed": sum(v.changed for v in both), "unchanged": sum(not v.changed for v in both),
                "regressed": sum(v.regressed for v in self.valences),
                "only_old": sum(v.presence == "old" for v in self.valences),
                "only_new": sum(v.presence == "new" for v in self.valences)}

    def as_dict(self):
        """The JSON structure of the module docstring (schema ``certify-diff/1``)."""
        return {"format": FORMAT,
                "old": {"path": self.old, "certificates": self.old_count},
                "new": {"path": self.new, "certificates": self.new_count},
                "regressed": self.regressed, "counts": self.counts(),
                "valences": [v.as_dict() for v in self.valences]}

    def to_json(self):
        """:meth:`as_dict` as indented JSON text."""
        return json.dumps(self.as_dict(), indent=2) + "\n"

    def text(self, verbose=False):
        """The table for people (module docstring); verbose: one block per valence, reasons uncut."""
        lines = [f"OLD {self.old} ({_count(self.old_count, 'certificate')})",
                 f"NEW {self.new} ({_count(self.new_count, 'certificate')})"]
        limit = None if verbose else _REASON_CHARS
        for scheme in dict.fromkeys(v.scheme for v in self.valences):
            mine = [v for v in self.valences if v.scheme == scheme]
            changed = [v for v in mine if v.presence == "both" and v.changes]
            if verbose:
                for v in changed:
                    lines += [""] + _valence_block(v, limit)
            elif changed:
                lines += [""] + _scheme_block(scheme, changed, limit)
            for side, where in (("old", "OLD"), ("new", "NEW")):
                for status in dict.fromkeys(getattr(v, side).status["text"] for v in mine if v.presence == side):
                    only = [v for v in mine if v.presence == side and getattr(v, side).status["text"] == status]
                    mark = "  REGRESSED" if only[0].regressed else ""
                    lines += ["", f"{scheme} N = {_valence_list([v.N for v in only])}: only in {where} "
                                  f"({_cut(status, limit)}){mark}"]
        lines += [""] + self._summary()
        return "\n".join(lines) + "\n"

    def _summary(self):
        c = self.counts()
        same = [v for v in self.valences if v.presence == "both" and not v.changed]
        out = []
        if same:
            schemes = dict.fromkeys(v.scheme for v in same)
            listed = "; ".join(f"{s} N = {_valence_list([v.N for v in same if v.scheme == s])}" for s in schemes)
            elsewhere = [v for v in same if not v.content_identical]
            note = (f" (the hashed content differs elsewhere at {len(elsewhere)} of them: claim values, "
                    "spectrum or quadtrees)") if elsewhere else ""
            out.append(f"no change: {listed}{note}")
        regress = (f"{c['regressed']} regressed (certified in OLD, not certified or missing in NEW)"
                   if c["regressed"] else "no regression")
        out.append(f"{_count(c['valences'], 'valence')}: {c['changed']} changed, {c['unchanged']} unchanged, "
                   f"{c['only_old']} only in OLD, {c['only_new']} only in NEW; {regress}")
        return out


# ---------------------------------------------------------------- the command

class _DiffParser(OneLineParser):
    error_class = InputError


def _parser():
    p = _DiffParser(prog="certify diff", description=(
        "What changed between two certificates (or two folders of certificates, matched by scheme and N): "
        "weights, claims, figures, status. Reads hash-checked files without replaying them "
        "(`certify verify` replays). Exit 0: nothing certified became uncertified; 1: something "
        "regressed; 2: bad input."))
    p.add_argument("old", metavar="OLD", help="a certificate file or a folder of certificates")
    p.add_argument("new", metavar="NEW", help="a certificate file or a folder of certificates (the same kind as OLD)")
    p.add_argument("--json", action="store_true", help="the certify-diff/1 JSON structure instead of the table")
    p.add_argument("-v", "--verbose", action="store_true", help="one block per valence, every value, reasons uncut")
    return p


def diff_main(argv):
    """``certify diff OLD NEW [--json] [-v]``; returns the exit status (0, 1 regressed, 2 bad input)."""
    try:
        args = _parser().parse_args(argv)
        result = diff_paths(args.old, args.new)
    except SystemExit as exc:   # only --help exits here (errors raise InputError)
        return 0 if exc.code in (0, None) else 2
    except InputError as exc:
        print(f"certify diff: error: {exc}", file=sys.stderr)
        return 2
    sys.stdout.write(result.to_json() if args.json else result.text(verbose=args.verbose))
    return 1 if result.regressed else 0
