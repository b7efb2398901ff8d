"""What a local cluster's fork server imports before it forks the workers (cluster.py).

A worker forked from the server starts with these modules imported and numba's CPU target set up,
instead of each worker doing it in its first run: raildyn's scenario and simulation modules and
the study's run module (about 1 s), and numba's registries of implementations (0.4-0.5 s, see
:func:`raildyn._compiled.set_up_target`). docs/performance.md has the measurements.
"""

import raildyn.scenario  # noqa: F401  (imported for the forked workers)
import raildyn.simulation  # noqa: F401
import raildyn.study.run  # noqa: F401
from raildyn._compiled import set_up_target

set_up_target()
