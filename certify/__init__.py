"""certify: computer-checked proofs of the claims of Novara-Romani (CAGD 2015) for quad-based
interpolatory subdivision schemes near extraordinary vertices.

Three parts, imports one way: :mod:`certify.model` (the specification: scheme files, the
expression grammar, exact cyclotomic arithmetic, topology, Fourier blocks) <- :mod:`certify.check`
(the checker and the decision rules) <- the producer (conditions -> spectrum -> charmap ->
regularity -> certificate -> archive -> cli).  The Python API is :mod:`certify.api`, whose names
are available here (loaded on first use, so ``import certify.check`` stays closed).
"""

__version__ = "0.3.0"

_API = ("Result", "Verified", "load_scheme", "scheme_from_text", "scheme_from_dict", "certify_valence",
        "certify_valences", "verify", "compare", "available_schemes", "SCHEMES_DIR", "Scheme", "SchemeError")
__all__ = ["__version__", *_API]


def __getattr__(name):
    if name in _API:
        from . import api
        return getattr(api, name)
    raise AttributeError(f"module 'certify' has no attribute {name!r}")
