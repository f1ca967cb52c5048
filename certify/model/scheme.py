"""Scheme definitions: TOML files of exact weight expressions (see the README for the format).

A scheme file gives, for a valence N, the weights alpha_{2j-1,N}, beta_{2j-1,N} and
gamma_{2j,N}, j = 1..N, of the edge rule (2.3)/(2.4) and the face rule (2.5)/(2.6).
Either per valence (``[valence.3]``: lists of N expressions) or for every valence
N >= min_N (``[valence.general]``: a ``default`` expression in N and j plus
overrides keyed by an index expression such as ``"1"``, ``"N"`` or ``"N-1"``).

Top-level keys: ``format = 1``, ``name`` (a safe slug), optional ``title`` and
``reference`` (strings), optional ``complex_weights`` (default false: every weight
must be a real number, decided exactly at each valence; ``complex_weights = true``
declares that non-real weights are intended) and the ``[valence.*]`` tables (keys
``alpha``, ``beta``, ``gamma``, optional ``min_N``, ``reconstructed`` (a list of
family names) and ``notes`` (a string)).

Loading checks everything that can be checked without a valence (syntax, names,
keys, types); :meth:`Scheme.weights` checks the rest for one N (counts, ambiguous or
out-of-range overrides, division by zero, real weights).  Every error is a
:class:`SchemeError` whose one-line message names the file and the weight.

Limits: a file has at most :data:`MAX_SCHEME_BYTES` bytes; valences (table keys,
``min_N``, the N of :meth:`Scheme.weights`) are at most :data:`MAX_VALENCE`; each
expression obeys the limits of :mod:`certify.model.expr` (length, nesting, exponents,
bits, and the conductor M <= MAX_CONDUCTOR of the field of all weights of one
valence), and the exact evaluation of the 3N weights of one valence shares one work
allowance (3N times :data:`certify.model.expr.MAX_WORK_PER_WEIGHT`).  Every limit is
checked before the work it bounds is done.
"""

import json
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path

from .canonical import content_hash
from .expr import (MAX_CONDUCTOR, ExpressionError, Meter, conductor, evaluate, evaluate_rational, parse,
                   real_by_construction)
from .field import field
from .numtheory import lcm

__all__ = ["SchemeError", "Scheme", "Weights", "load_scheme", "scheme_from_data", "scheme_from_text", "validate_definition", "NAME_PATTERN", "scheme_path", "subscript", "weight_label", "SCHEMES_DIR", "FAMILIES", "MAX_VALENCE", "MAX_SCHEME_BYTES"]

def _schemes_dir():
    """The shipped scheme files: ``schemes/`` of a source checkout (editable install), else the copy a
    wheel installs as ``certify/schemes/`` (pyproject maps the top-level folder to that package data)."""
    here = Path(__file__).resolve().parent.parent          # the certify package
    checkout = here.parent / "schemes"
    return checkout if (checkout.is_dir() and (here.parent / "pyproject.toml").is_file()) else here / "schemes"


SCHEMES_DIR = _schemes_dir()
FAMILIES = ("alpha", "beta", "gamma")
_TOP_KEYS = {"format", "name", "title", "reference", "complex_weights", "valence"}
NAME_PATTERN = re.compile(r"[a-z0-9][a-z0-9_-]{0,63}")
_VALENCE_KEYS = set(FAMILIES) | {"min_N", "reconstructed", "notes"}
_VALENCE_KEY = re.compile(r"[0-9]{1,7}")

MAX_VALENCE = 1000
"""Largest valence N: of a ``[valence.N]`` table, of ``min_N`` and of :meth:`Scheme.weights`.  The
paper's tables and the archive stop at N = 50; at N = 1000 the 3000 exact weights of Li-Ma-Bao
take seconds, and every later step of a certificate grows faster than N."""

MAX_SCHEME_BYTES = 1_000_000
"""Largest scheme file (bytes; characters for :func:`scheme_from_text`).  The shipped files have
about 3 kB; an explicit ``[valence.1000]`` table of 3000 short weights has about 40 kB."""


def _quoted(text, width=40):
    """A string as the user wrote it, double-quoted and escaped (one line), shortened; another value
    described by :func:`_value_text`."""
    if not isinstance(text, str):
        return _value_text(text)
    return json.dumps(text if len(text) <= width else text[:width - 10] + "...")


def _first_key(keys):
    """The first of some table keys (sorted), as a short Python repr, for 'unknown key' messages."""
    return repr(sorted(k[:40] if isinstance(k, str) else _value_text(k) for k in keys)[0])


_PLAIN_KEY = re.compile(r"[A-Za-z0-9_+\-*/^(). ]{1,40}")


def _key_text(key):
    """A table key for a label: as written if it is short and plain (``beta[N-1]``), else quoted."""
    return key if isinstance(key, str) and _PLAIN_KEY.fullmatch(key) else _quoted(key)


def _short(value, width=40):
    """str(value) (a number of at most a few thousand digits), shortened to about width characters."""
    text = str(value)
    return text if len(text) <= width else f"{text[:width // 2]}...({len(text)} characters)"


def _value_text(value):
    """A short one-line description of a TOML/JSON value, for messages."""
    if isinstance(value, int) and not isinstance(value, bool):
        return str(value) if value.bit_length() <= 64 else f"an integer of {value.bit_length()} bits"
    if isinstance(value, str):
        return _quoted(value)
    if isinstance(value, (float, bool)):
        return repr(value)
    return type(value).__name__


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
        self.complex_weights = data.get("complex_weights", False)
        self._valence = {}
        self._general = None
        self._weights = {}
        for key, table in data["valence"].items():
            parsed = self._parse_valence(key, table)
            if key == "general":
                self._general = parsed
            elif int(key) in self._valence:
                raise self.error(f"[valence.{key}]: valence {int(key)} is given twice")
            else:
                self._valence[int(key)] = parsed

    # -- loading -------------------------------------------------------------------------
    def error(self, message):
        return SchemeError(f"{self.path}: {message}")

    def _parse_valence(self, key, table):
        plain = isinstance(key, str) and (key == "general" or _VALENCE_KEY.fullmatch(key))
        where = f"[valence.{key}]" if plain else f"[valence.{_quoted(key)}]"
        if key != "general" and not (plain and 3 <= int(key) <= MAX_VALENCE):
            raise self.error(f"{where}: a valence must be an integer in 3..{MAX_VALENCE} (MAX_VALENCE) or 'general'")
        if not isinstance(table, dict):
            raise self.error(f"{where} must be a table")
        unknown = set(table) - _VALENCE_KEYS
        if unknown:
            raise self.error(f"{where}: unknown key {_first_key(unknown)}")
        min_N = table.get("min_N", 5 if key == "general" else int(key))
        if type(min_N) is not int or not 3 <= min_N <= MAX_VALENCE:
            raise self.error(f"{where}: min_N must be an integer in 3..{MAX_VALENCE} (MAX_VALENCE), "
                             f"not {_value_text(min_N)}")
        reconstructed = table.get("reconstructed", [])
        if not isinstance(reconstructed, list) or not all(isinstance(f, str) for f in reconstructed):
            raise self.error(f"{where}: reconstructed must be a list of family names")
        for family in reconstructed:
            if family not in FAMILIES:
                raise self.error(f"{where}: reconstructed names an unknown family {_quoted(family)}")
        if not isinstance(table.get("notes", ""), str):
            raise self.error(f"{where}: notes must be a string")
        out = {"min_N": min_N, "reconstructed": tuple(reconstructed)}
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
        if len(spec) > MAX_VALENCE + 1:      # distinct indices in 1..N <= MAX_VALENCE, and 'default'
            raise self.error(f"{where}: {family} has {len(spec)} entries, more than a default and "
                             f"{MAX_VALENCE} (MAX_VALENCE) overrides")
        out = {}
        for index, text in spec.items():
            label = f"{where} {family}[{_key_text(index)}]"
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
        if type(N) is not int or N > MAX_VALENCE:
            raise self.error(f"valence N={_value_text(N)}: valences are integers up to {MAX_VALENCE} (MAX_VALENCE)")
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
                label = f"{where} {family}[{_key_text(index)}]"
                try:
                    j = evaluate_rational(index_tree, {"N": N})
                except ExpressionError as exc:
                    raise self.error(f"{label} at N={N}: {exc}") from None
                if j.denominator != 1:
                    raise self.error(f"{label} at N={N}: the index {_quoted(index)} is {_short(j)}, not an integer")
                if not 1 <= j <= N:
                    raise self.error(f"{label} at N={N}: the index {_quoted(index)} is {_short(j)}, outside 1..{N}")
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
        """The 3N weights at N: the field of all of them first (M <= MAX_CONDUCTOR), then their values;
        one Meter bounds the work of both passes."""
        trees = self.trees(N)
        where, table = self._table(N)
        meter = Meter(weights=3 * N)
        M = N
        for family in FAMILIES:
            for j, tree in enumerate(trees[family], start=1):
                try:
                    M = lcm(M, conductor(tree, {"N": N, "j": j}, meter))
                    if M > MAX_CONDUCTOR:
                        raise ExpressionError(f"with N and the weights before it, the field Q(zeta_M) needs M = {M}, "
                                              f"more than {MAX_CONDUCTOR} (MAX_CONDUCTOR)")
                except ExpressionError as exc:
                    raise self.error(f"{where} {weight_label(family, j)} at N={N}: {exc}") from None
        F = field(M)
        values = {}
        for family in FAMILIES:
            values[family] = []
            for j, tree in enumerate(trees[family], start=1):
                try:
                    value = evaluate(tree, {"N": N, "j": j}, F, meter)
                    real = self.complex_weights or self._real(tree, {"N": N, "j": j}, value, meter)
                except ExpressionError as exc:
                    raise self.error(f"{where} {weight_label(family, j)} at N={N}: {exc}") from None
                if not real:
                    raise self.error(f"{where} weight {weight_label(family, j)} at N={N} is not real "
                                     "(add 'complex_weights = true' to the file if complex weights are intended)")
                values[family].append(value)
        return Weights(self, N, trees, F, values, table["reconstructed"])

    @staticmethod
    def _real(tree, env, value, meter):
        """The weight is real: by construction, or else decided exactly (conj(value) == value)."""
        if value.is_rational() or real_by_construction(tree, env, meter):
            return True
        meter.charge(value.field.work_conj(value))
        return value.is_real()


def scheme_path(name_or_path):
    """Resolve --scheme: a name of a file in schemes/ (without .toml) or a path to a file."""
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        return p
    return SCHEMES_DIR / f"{name_or_path}.toml"


def validate_definition(data, origin):
    """Check the top level of a scheme definition (parsed TOML); returns data or raises SchemeError.

    The name must be a safe slug (:data:`NAME_PATTERN`): it becomes a folder name.
    """
    if not isinstance(data, dict):
        raise SchemeError(f"{origin}: a scheme definition is a table")
    unknown = set(data) - _TOP_KEYS
    if unknown:
        raise SchemeError(f"{origin}: unknown key {_first_key(unknown)}")
    if type(data.get("format")) is not int or data["format"] != 1:
        raise SchemeError(f"{origin}: 'format = 1' is required")
    for key in ("name", "valence"):
        if key not in data:
            raise SchemeError(f"{origin}: missing '{key}'")
    name = data["name"]
    if not isinstance(name, str) or not NAME_PATTERN.fullmatch(name):
        raise SchemeError(f"{origin}: name {str(name)[:60]!r} is not a safe name (lower-case letters, digits, "
                          "'-' and '_', starting with a letter or digit, at most 64 characters)")
    for key in ("title", "reference"):
        if not isinstance(data.get(key, ""), str):
            raise SchemeError(f"{origin}: {key} must be a string")
    if not isinstance(data.get("complex_weights", False), bool):
        raise SchemeError(f"{origin}: complex_weights must be true or false")
    if not isinstance(data["valence"], dict) or not data["valence"]:
        raise SchemeError(f"{origin}: [valence.*] tables are required")
    return data


def scheme_from_data(data, origin="<definition>"):
    """A Scheme from a definition already parsed (a dict, e.g. embedded in a certificate)."""
    return Scheme(origin, validate_definition(data, origin))


def scheme_from_text(text, origin="<string>"):
    """A Scheme from the text of a TOML scheme file (at most MAX_SCHEME_BYTES characters)."""
    if len(text) > MAX_SCHEME_BYTES:
        raise SchemeError(f"{origin}: a scheme file has at most {MAX_SCHEME_BYTES} characters (MAX_SCHEME_BYTES)")
    try:
        data = tomllib.loads(text)
    except ValueError as exc:            # TOMLDecodeError, or an integer beyond Python's digit limit
        raise SchemeError(f"{origin}: not a valid TOML scheme file ({str(exc).splitlines()[0]})") from None
    except RecursionError:               # tomllib parses nested arrays and tables recursively
        raise SchemeError(f"{origin}: not a valid TOML scheme file (arrays or tables nested too deeply)") from None
    return scheme_from_data(data, origin)


def load_scheme(name_or_path):
    """Load and validate a scheme file; raises SchemeError with a one-line message."""
    path = scheme_path(name_or_path)
    try:
        with path.open("rb") as handle:
            raw = handle.read(MAX_SCHEME_BYTES + 1)
    except OSError as exc:
        hint = ""
        if path.parent == SCHEMES_DIR and not Path(name_or_path).suffix:
            hint = f" (available: {', '.join(available_schemes())})"
        raise SchemeError(f"{path}: cannot read scheme file ({exc.strerror or exc}){hint}") from None
    if len(raw) > MAX_SCHEME_BYTES:
        raise SchemeError(f"{path}: larger than {MAX_SCHEME_BYTES} bytes (MAX_SCHEME_BYTES)")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SchemeError(f"{path}: not a valid TOML scheme file ({exc})") from None
    return scheme_from_text(text, path)


def available_schemes():
    """Names of the scheme files in schemes/."""
    return sorted(p.stem for p in SCHEMES_DIR.glob("*.toml"))
