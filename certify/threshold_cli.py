"""``certify threshold [-o FILE] [--verify FILE]``: the Condition 4.a threshold certificate.

Without options: build the certificate (:func:`certify.condition4.build_threshold_certificate`),
replay it with the checker (:func:`certify.check.replay_threshold.verify_threshold_content`) and
print the exact admissible sigma interval.  ``-o FILE`` also writes it (atomically; the file is
``{"certificate": content, "content_sha256": ...}`` with no date, so it is byte-reproducible).
``--figure FILE`` draws the admissible region with the
sigma lines of Fig. 3 (docs/figures/condition4.png).  ``--verify FILE`` replays a recorded certificate instead: one OK or FAIL line.  Exit status: 0 OK,
1 a certificate that does not replay, 2 bad input (an unwritable output, an unreadable file).

The lead hooks it into :mod:`certify.cli` with :func:`add_parser` and :func:`run` (or
:func:`threshold_main` for the ``argv`` style of the other subcommands).
"""

import argparse
import sys

__all__ = ["add_parser", "run", "threshold_main", "threshold_text", "DEFAULT_PATH"]

DEFAULT_PATH = "certificates/condition4/threshold.json"
DESCRIPTION = ("Prove the exact set of sigma for which Condition 4.a's line C = 25/64 - sigma (1 + c) keeps the four "
               "eigenvalues of (4.5) below 1/4 in modulus for every c in (-1, 1], write it as a certificate and "
               "replay it with the checker; or replay a recorded one (--verify).")


def _configure(p):
    p.add_argument("-o", "--out", default=None, metavar="FILE",
                   help=f"write the certificate to FILE (the archive's copy: {DEFAULT_PATH})")
    p.add_argument("--verify", default=None, metavar="FILE", help="replay a recorded threshold certificate")
    p.add_argument("--figure", default=None, metavar="FILE",
                   help="also draw the admissible region with the sigma lines of Fig. 3 (PNG; needs certify[plot])")
    return p


def add_parser(subparsers):
    """Add the ``threshold`` subcommand to an argparse subparsers object (its handler: :func:`run`)."""
    p = _configure(subparsers.add_parser("threshold", help="the exact Condition 4.a threshold", description=DESCRIPTION))
    p.set_defaults(func=run)
    return p


def threshold_text(content):
    """The certificate file's text: canonical content and its hash (no date: byte-reproducible)."""
    from .certificate import document_text
    return document_text(content)


def _verify_file(path, out):
    from .check.errors import CheckFailure
    from .check.replay_threshold import verify_threshold_file
    try:
        result = verify_threshold_file(path)
    except CheckFailure as exc:
        print(f"FAIL {path}: {exc}", file=out)
        return 1
    print(f"{result.line()} [{path}]", file=out)
    return 0


def run(args, out=None):
    """Run the subcommand for parsed ``args`` (with ``out`` and ``verify``); returns the exit status."""
    out = sys.stdout if out is None else out
    if args.verify is not None:
        return _verify_file(args.verify, out)
    from .certificate import write_atomic_text
    from .check.errors import CheckFailure
    from .check.replay_threshold import verify_threshold_content
    from .condition4 import build_threshold_certificate
    content = build_threshold_certificate()
    try:
        result = verify_threshold_content(content)
    except CheckFailure as exc:                      # a producer bug: never written
        print(f"FAIL (fresh certificate): {exc}", file=out)
        return 1
    if args.out is not None:
        try:
            write_atomic_text(args.out, threshold_text(content))
        except OSError as exc:
            print(f"certify: error: {args.out}: {exc.strerror or exc}", file=sys.stderr)
            return 2
    if getattr(args, "figure", None):
        from .condition4 import approx_draw_region
        from .plot import drawn
        if drawn(lambda: approx_draw_region(content, args.figure), args.figure):
            return 2
    print(result.line() + (f" [written to {args.out}]" if args.out else ""), file=out)
    return 0


def threshold_main(argv):
    """``certify threshold ...`` from an argument list (the style of the other subcommands)."""
    return run(_configure(argparse.ArgumentParser(prog="certify threshold", description=DESCRIPTION)).parse_args(argv))


if __name__ == "__main__":
    sys.exit(threshold_main(sys.argv[1:]))
