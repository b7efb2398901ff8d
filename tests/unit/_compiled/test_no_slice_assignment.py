"""The run's kernels assign no array into a slice (docs/architecture.md, "Compiled kernels").

numba compiles ``a[i] = b`` and ``a[i] += b`` with an array ``b`` through a shape check whose
error message formats both shapes: numba's string machinery, linked into every kernel that has
one. From an empty cache that cost a DIFF run's first compilation about 10 s of its wall time on
two cores (docs/performance.md); the kernels write such rows element by element or with
``np.dot(a, b, out)`` instead. The check compiles a run's kernels from an empty cache (a minute of
CPU: slow) and reads every compiled function's typed IR; a small function with such an
assignment shows that the check finds one.
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

_SCAN = textwrap.dedent("""
    import importlib, pkgutil, sys
    import numpy as np
    from numba import njit
    from numba.core import ir, types
    from numba.core.registry import CPUDispatcher
    import raildyn
    from raildyn._compiled.first_compile import recorded, _dispatcher

    def sites(dispatcher):
        for cres in dispatcher.overloads.values():
            annotation = cres.type_annotation
            for block in annotation.blocks.values():
                for stmt in block.body:
                    if (isinstance(stmt, (ir.SetItem, ir.StaticSetItem))
                            and isinstance(annotation.typemap.get(stmt.value.name), types.Array)):
                        yield f"{stmt.loc.filename.split('src/')[-1]}:{stmt.loc.line}"

    @njit
    def control(a, b):
        a[0] = b
    control(np.zeros((2, 3)), np.ones(3))
    assert list(sites(control)), "the check finds no assignment of an array into a slice"
    for module, name, signatures in recorded(sys.argv[1]):
        kernel = _dispatcher(module, name)
        for signature in signatures:
            kernel.compile(signature)
    found = set()
    for info in pkgutil.walk_packages(raildyn.__path__, "raildyn."):
        for value in vars(importlib.import_module(info.name)).values():
            if isinstance(value, CPUDispatcher):
                found.update(sites(value))
    print("\\n".join(sorted(found)))
""")


@pytest.mark.slow
@pytest.mark.parametrize("method", ["DIFF", "NN", "TABLE", "DIST"])
def test_the_run_kernels_assign_no_array_into_a_slice(tmp_path, method):
    scan = subprocess.run([sys.executable, "-c", _SCAN, method], env={**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)},
                          capture_output=True, text=True, timeout=1800)
    assert scan.returncode == 0, scan.stderr
    assert scan.stdout.split() == []
