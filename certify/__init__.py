"""certify: computer-checked proofs of the claims of Novara-Romani (CAGD 2015) for quad-based
interpolatory subdivision schemes near extraordinary vertices.

Data flows one way: scheme -> field/expr -> topology -> blocks -> conditions -> spectrum ->
charmap -> regularity -> certificate -> cli.  The checker (certify.checker) is independent.
"""

__version__ = "0.2.0"
