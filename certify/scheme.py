"""Scheme definitions: TOML files of exact weight expressions (see the README for the format).

A scheme file gives, for a valence N, the weights alpha_{2j-1,N}, beta_{2j-1,N} and
gamma_{2j,N}, j = 1..N, of the edge rule (2.3)/(2.4) and the face rule (2.5)/(2.6).
Either per valence (``[valence.3]``: lists of N expressions) or for every valence
N >= min_N (``[valence.general]``: a ``default`` expression in N and j plus
overrides keyed by an index expression such as ``"1"``, ``"N"`` or ``"N-1"``).

Loading checks everything that can be checked without a valence (syntax, names,
keys); :meth:`Scheme.weights` checks the rest for one N (counts, ambiguous or
out-of-range overrides, division by zero).  Every error is a :class:`SchemeError`
whose one-line message names the file and the weight.
"""

import tomllib
from dataclasses import dataclass
from pathlib import Path

from .encode import content_hash
from .expr import ExpressionError, conductor, evaluate, evaluate_rational, parse
from .field import field
from .numtheory import lcm

__all__ = ["SchemeError", "Scheme", "Weights", "load_scheme", "scheme_path", "subscript", "weight_label", "SCHEMES_DIR", "FAMILIES"]

SCHEMES_DIR = Path(__file__).resolve().parent.parent / "schemes"
FAMILIES = ("alpha", "beta", "gamma")
_TOP_KEYS = {"format", "name", "title", "reference", "valence"}
_VALENCE_KEYS = set(FAMILIES) | {"min_N", "reconstructed", "notes"}


class SchemeError(ValueError):
    """A scheme file that cannot be used; the message is one line and names file and weight."""


def subscript(family, j):
    """The paper's subscript of weight j of a family: 2j-1 for alpha and beta, 2j for gamma."""
    return 2 * j if family == "gamma" else 2 * j - 1


def weight_label(family, j):
    """The paper's name of a weight, e.g. weight_label('beta', 3) == 'beta_5 (j=3)'."""
    return f"{family}_{subscript(family, j)} (j={j})"


@dataclass(frozen=True)
class Weights:
    """The weights of one scheme at one valence N: exact syntax trees and their exact values.

    ``values[family][j-1]`` is the exact value of the weight in Q(zeta_M), M = ``field.M``,
    where M is a multiple of N (so omega = exp(2 pi i / N) is in the field too).
    """

    scheme: "Scheme"
    N: int
    trees: dict
    field: object
    values: dict
    reconstructed: tuple

    def alpha(self, j):
        return self.values["alpha"][j - 1]

    def beta(self, j):
        return self.values["beta"][j - 1]

    def gamma(self, j):
        return self.values["gamma"][j - 1]


class Scheme:
    """A parsed scheme file."""

    def __init__(self, path, data):
        self.path = str(path)
        self.data = data
        self.name = data["name"]
        self.title = data.get("title", "")
        self.reference = data.get("reference", "")
        self._valence = {}
        self._general = None
        self._weights = {}
        for key, table in data["valence"].items():
            parsed = self._parse_valence(key, table)
            if key == "general":
                self._general = parsed
            else:
                self._valence[int(key)] = parsed

    # -- loading -------------------------------------------------------------------------
    def error(self, message):
        return SchemeError(f"{self.path}: {message}")

    def _parse_valence(self, key, table):
        where = f"[valence.{key}]"
        if key != "general" and not (key.isdigit() and int(key) >= 3):
            raise self.error(f"{where}: a valence must be an integer >= 3 or 'general'")
        if not isinstance(table, dict):
            raise self.error(f"{where} must be a table")
        unknown = set(table) - _VALENCE_KEYS
        if unknown:
            raise self.error(f"{where}: unknown key {sorted(unknown)[0]!r}")
        out = {"min_N": table.get("min_N", 5 if key == "general" else int(key)),
               "reconstructed": tuple(table.get("reconstructed", ()))}
        if not isinstance(out["min_N"], int) or out["min_N"] < 3:
            raise self.error(f"{where}: min_N must be an integer >= 3")
        for family in out["reconstructed"]:
            if family not in FAMILIES:
                raise self.error(f"{where}: reconstructed names an unknown family {family!r}")
        for family in FAMILIES:
            if family not in table:
                raise self.error(f"{where}: missing {family}")
            out[family] = self._parse_family(where, key, family, table[family])
        return out

    def _parse_family(self, where, key, family, spec):
        if key != "general":
            N = int(key)
            if not isinstance(spec, list):
                raise self.error(f"{where}: {family} must be a list of {N} expressions")
            if len(spec) != N:
                raise self.error(f"{where}: {family} has {len(spec)} weights, valence {N} needs {N}")
            return [self._parse_one(f"{where} {weight_label(family, j)}", text)
                    for j, text in enumerate(spec, start=1)]
        if not isinstance(spec, dict):
            raise self.error(f"{where}: {family} must be a table with 'default' and index overrides")
        out = {}
        for index, text in spec.items():
            label = f"{where} {family}[{index}]"
            index_tree = None
            if index != "default":
                try:
                    index_tree = parse(index)
                    evaluate_rational(index_tree, {"N": 5})
                except ExpressionError as exc:
                    raise self.error(f"{label}: bad index expression ({exc})") from None
            out[index] = (index_tree, self._parse_one(label, text))
        return out

    def _parse_one(self, label, text):
        try:
            return parse(text)
        except ExpressionError as exc:
            raise self.error(f"{label}: {exc}") from None

    # -- use -------------------------------------------------------------------------------
    def sha256(self):
        """SHA-256 of the definition in canonical form (the parsed TOML data as canonical JSON)."""
        return content_hash(self.data)

    def defines(self, N):
        """True if the file gives weights for valence N."""
        return N in self._valence or (self._general is not None and N >= self._general["min_N"])

    def explicit_valences(self):
        return sorted(self._valence)

    def _table(self, N):
        if N in self._valence:
            return f"[valence.{N}]", self._valence[N]
        if self._general is not None and N >= self._general["min_N"]:
            return "[valence.general]", self._general
        raise self.error(f"no weights for valence N={N}")

    def trees(self, N):
        """The syntax trees of the 3N weights at valence N: {family: [tree_j for j = 1..N]}."""
        where, table = self._table(N)
        if where != "[valence.general]":
            return {family: list(table[family]) for family in FAMILIES}
        out = {}
        for family in FAMILIES:
            spec = table[family]
            chosen = [None] * N
            for index, (index_tree, tree) in spec.items():
                if index == "default":
                    continue
                label = f"{where} {family}[{index}]"
                try:
                    j = evaluate_rational(index_tree, {"N": N})
                except ExpressionError as exc:
                    raise self.error(f"{label} at N={N}: {exc}") from None
                if j.denominator != 1 or not 1 <= j <= N:
                    raise self.error(f"{label} at N={N}: index {j} is outside 1..{N}")
                if chosen[int(j) - 1] is not None:
                    raise self.error(f"{label} at N={N}: {weight_label(family, int(j))} is given twice")
                chosen[int(j) - 1] = tree
            for j in range(1, N + 1):
                if chosen[j - 1] is None:
                    if "default" not in spec:
                        raise self.error(f"{where} at N={N}: no expression for {weight_label(family, j)}")
                    chosen[j - 1] = spec["default"][1]
            out[family] = chosen
        return out

    def weights(self, N):
        """Exact weights at valence N, in the smallest Q(zeta_M) with N | M that holds them all.

        Computed once per N and kept (weights are never modified).
        """
        if N not in self._weights:
            self._weights[N] = self._evaluate(N)
        return self._weights[N]

    def _evaluate(self, N):
        trees = self.trees(N)
        where, table = self._table(N)
        M = N
        for family in FAMILIES:
            for j, tree in enumerate(trees[family], start=1):
                try:
                    M = lcm(M, conductor(tree, {"N": N, "j": j}))
                except ExpressionError as exc:
                    raise self.error(f"{where} {weight_label(family, j)} at N={N}: {exc}") from None
        F = field(M)
        values = {}
        for family in FAMILIES:
            values[family] = []
            for j, tree in enumerate(trees[family], start=1):
                try:
                    values[family].append(evaluate(tree, {"N": N, "j": j}, F))
                except ExpressionError as exc:
                    raise self.error(f"{where} {weight_label(family, j)} at N={N}: {exc}") from None
        return Weights(self, N, trees, F, values, table["reconstructed"])


def scheme_path(name_or_path):
    """Resolve --scheme: a name of a file in schemes/ (without .toml) or a path to a file."""
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        return p
    return SCHEMES_DIR / f"{name_or_path}.toml"


def load_scheme(name_or_path):
    """Load and validate a scheme file; raises SchemeError with a one-line message."""
    path = scheme_path(name_or_path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise SchemeError(f"{path}: cannot read scheme file ({exc.strerror or exc})") from None
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise SchemeError(f"{path}: not a valid TOML scheme file ({str(exc).splitlines()[0]})") from None
    unknown = set(data) - _TOP_KEYS
    if unknown:
        raise SchemeError(f"{path}: unknown key {sorted(unknown)[0]!r}")
    if data.get("format") != 1:
        raise SchemeError(f"{path}: 'format = 1' is required")
    for key in ("name", "valence"):
        if key not in data:
            raise SchemeError(f"{path}: missing '{key}'")
    if not isinstance(data["valence"], dict) or not data["valence"]:
        raise SchemeError(f"{path}: [valence.*] tables are required")
    return Scheme(path, data)


def available_schemes():
    """Names of the scheme files in schemes/."""
    return sorted(p.stem for p in SCHEMES_DIR.glob("*.toml"))
