"""Re-run chosen mutmut 3 mutants against chosen test files, in one process (docs/mutation-testing.md).

usage: MUTMUT_PYTHON tools/mutants_harness.py CLONE NAMES_FILE TEST_FILE...

CLONE is a private clone in which `mutmut run` was done (its `mutants/` folder holds the trampolined
copy); NAMES_FILE lists one mutant name per line (text after ':' ignored); the test files are copied by
the caller into CLONE/mutants/tests first (further pytest arguments, e.g. ``-k EXPR``, may follow them).
Prints "killed", "SURVIVED" or "rc=N" per mutant.  The tests are first run once without a mutant: if they
do not pass on the clone's own code, every mutant would be reported killed, so the harness stops there.

Run it with the Python of the virtual environment that has mutmut (the trampolines import it): with
another interpreter every test errors and every mutant is reported killed.  A mutant that loops forever
hangs the run (mutmut's own run reports those as timeouts): leave those out of NAMES_FILE.
"""
import contextlib
import io
import os
import sys

import mutmut  # noqa: F401  (fail here, not in every test, when run with the wrong interpreter)
import pytest

clone, names_file, tests = sys.argv[1], sys.argv[2], sys.argv[3:]
names = [line.split(':')[0].strip() for line in open(names_file) if line.strip()]
root = os.path.join(clone, 'mutants')
os.chdir(root)
sys.path.insert(0, root)
sys.path.insert(0, os.path.join(root, 'tests'))


def _run(name):
    os.environ['MUTANT_UNDER_TEST'] = name
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf):
        rc = pytest.main(['-q', '-x', '-p', 'no:cacheprovider', '-p', 'no:randomly', *tests])
    return rc, buf.getvalue()


rc, out = _run('none')             # not a mutant name: every trampoline runs the original function
if rc != 0:
    sys.exit(f"the tests do not pass without a mutant (rc={int(rc)}); fix them first:\n{out[-2000:]}")
for n in names:
    rc, _ = _run(n)
    print(('killed  ' if rc == 1 else 'SURVIVED' if rc == 0 else f'rc={int(rc)}   ') + ' ' + n, flush=True)
