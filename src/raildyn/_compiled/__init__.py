"""numba runtime helpers shared by raildyn's compiled kernels: the kernel cache's stamp
(:mod:`.kernel_cache`, installed here, before any raildyn kernel is decorated), borrowed views,
cache-line prefetch, rotations and vector products, the one pool of threads per process, and
numba's CPU target set up before a process's first kernel (:func:`set_up_target`).

Every raildyn module that uses numba imports from this package before its first ``@njit``."""

from raildyn._compiled.kernel_cache import install as _install

_install()


def set_up_target() -> None:
    """Set numba's CPU target up now rather than at this process's first kernel: filling its
    registries of implementations takes 0.4-0.5 s (study/preload.py does it once for the workers
    a local cluster forks)."""
    from numba.core.registry import cpu_target

    cpu_target.target_context.refresh()
