"""``python3 -m hevsim.sweep SPEC [--scheduler ADDRESS] [--workers N] [--out DIR] [--json]``:
a sweep on a dask.distributed cluster (the code is hevsim._dask; see its docstring).

``hevsim.sweep`` is also the function ``hevsim.sweep(spec, client=None, ...)``: once this
module has been imported as ``hevsim.sweep`` it takes the function's place in the package, so
it is callable with the function's arguments.
"""
import sys
import types

from ._dask import SweepResult, main, run_job, sweep as _sweep  # noqa: F401  (re-exported)


class _CallableModule(types.ModuleType):
    def __call__(self, *args, **kwargs):
        return _sweep(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule

if __name__ == "__main__":
    sys.exit(main())
