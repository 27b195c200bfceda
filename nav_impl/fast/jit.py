"""Compile the closed loop of one pipeline with numba, once per machine: the kernels' text and the
pipeline's generated source are written into one module file named by their hash, whose functions
numba compiles with ``cache=True`` (a cache lives beside a real file; exec'd source has none).

Any change to the kernels, to the generated controller or to numba gives another file, so a stale
cache is never loaded. The cache directory is ``$NAVPROOF_CACHE_DIR`` or ``~/.cache/navproof``;
when it cannot be written the module compiles in memory, once per process.

Each module's first line stamps the kernels it was made from (``prune``): when a process builds its
module it deletes the modules of other kernels (edits, mutants, other checkouts) that no process has
used for ``STALE_AFTER_S`` (``UNMARKED_AFTER_S`` for a module without a use mark), with their numba
files. Use is marked in a ``.used`` file beside each module (touching the module itself would
change numba's source stamp and void its cache).
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib.util
import os
import sys
import tempfile
import time
from pathlib import Path
from types import ModuleType

from nav_impl.compile import SCALAR_NAMESPACE, CompiledPipeline
from nav_impl.fast import kernels

#: Whether numba is installed (otherwise ``nav_impl.fast`` uses its numpy path, nav_impl.fast.vector).
AVAILABLE = importlib.util.find_spec("numba") is not None and not os.environ.get("NAVPROOF_NO_NUMBA")

_TAIL = """

# ---- compile every kernel and the pipeline's run with numba --------------------------------------
from numba import njit as _njit  # noqa: E402

for _name in KERNELS:
    globals()[_name] = _njit(cache=CACHE, error_model="numpy", _nrt=_name in ALLOCATING)(globals()[_name])
"""

_GENERATED = "# ---- generated: the compiled pipeline (nav_impl.compile) ----"
#: The first line of a module names the kernels it was made from.
_STAMP = "# navproof loop kernels "
#: A module of other kernels is deleted once no process has used it for this long.
STALE_AFTER_S = 3600.0
#: The grace period of a module without a ``.used`` mark, whose use cannot be seen.
UNMARKED_AFTER_S = 7 * 86400.0

_MODULES: dict[str, ModuleType] = {}
#: Seconds each pipeline's first episode spent compiling (or loading the cache), by module name.
COMPILE_S: dict[str, float] = {}


def _cache_dir() -> Path:
    env = os.environ.get("NAVPROOF_CACHE_DIR")
    base = Path(env) if env else Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "navproof"
    return base / "loop"


def source(program: CompiledPipeline) -> str:
    """The module text for ``program``: the kernels, then the generated ``run`` (which replaces the
    kernels' placeholder), then the numba decorations."""
    text = Path(kernels.__file__).read_text()
    assert set(SCALAR_NAMESPACE) <= set(vars(kernels)), "the kernels define every name of the pipeline's namespace"
    return f"{text}\n\n{_GENERATED}\n{program.source}\n\n{program.glue}{_TAIL}"


def stamp(kernel_text: str) -> str:
    """The first line of every module compiled from ``kernel_text`` (with this numba)."""
    import numba

    digest = hashlib.sha256(f"{numba.__version__}\n{kernel_text.rstrip()}".encode()).hexdigest()[:20]
    return f"{_STAMP}{digest}"


def current_stamp() -> str:
    """The stamp of the kernels on disk: modules of other kernels are the ones ``prune`` may delete."""
    return stamp(Path(kernels.__file__).read_text())


def module(program: CompiledPipeline) -> ModuleType:
    """The compiled loop module of ``program`` (built and imported once per process)."""
    assert AVAILABLE, "nav_impl.fast.jit needs numba"
    import numba

    text = source(program)
    text = f"{stamp(text.partition(_GENERATED)[0])}\n{text}"  # a mutant's edited kernels get their own stamp
    key = hashlib.sha256(f"{numba.__version__}\n{text}".encode()).hexdigest()[:20]
    name = f"navproof_loop_{key}"
    if name in _MODULES:
        return _MODULES[name]
    path = _write(name, text)
    cache = path is not None
    if path is not None:
        with contextlib.suppress(OSError):  # a cache that cannot be tidied still works
            prune(path.parent, current_stamp(), keep=name)
    if path is None:
        path = Path(tempfile.mkdtemp(prefix="navproof-loop-")) / f"{name}.py"
        path.write_text(text)
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    mod.CACHE = cache  # type: ignore[attr-defined]
    sys.modules[name] = mod  # numba's cache unpickles references to the module by name
    spec.loader.exec_module(mod)
    _MODULES[name] = mod
    return mod


def _write(name: str, text: str) -> Path | None:
    """The module file in the cache directory (written atomically once), or None when it cannot be."""
    try:
        d = _cache_dir()
        d.mkdir(parents=True, exist_ok=True)
        path = d / f"{name}.py"
        if not path.exists() or path.read_text() != text:
            fd, tmp = tempfile.mkstemp(dir=d, suffix=".tmp")
            with os.fdopen(fd, "w") as f:
                f.write(text)
            os.replace(tmp, path)
        path.with_suffix(".used").touch()
        return path
    except OSError:
        return None


def prune(directory: Path, current: str, *, keep: str = "", now: float | None = None) -> list[str]:
    """Delete the modules in ``directory`` whose stamp line is not ``current`` and that were last used
    (built or loaded) more than STALE_AFTER_S ago, with their numba files; return their names.

    Safe beside other processes: a module in use was marked within the grace period (a process
    loads its module once, right after marking it); numba treats a vanished cache file as a miss;
    files are deleted one by one, and a file another process deleted first is skipped.
    """
    now = time.time() if now is None else now
    pruned: list[str] = []
    for path in sorted(directory.glob("navproof_loop_*.py")):
        name = path.stem
        if name == keep or _recent(path, now) or _first_line(path) == current:
            continue
        for f in sorted((directory / "__pycache__").glob(f"{name}.*")):
            if f.suffix in (".nbi", ".nbc", ".pyc"):
                f.unlink(missing_ok=True)
        path.unlink(missing_ok=True)
        path.with_suffix(".used").unlink(missing_ok=True)
        pruned.append(name)
    return pruned


def _recent(path: Path, now: float) -> bool:
    """Whether the module was used within the grace period: STALE_AFTER_S since its ``.used`` mark,
    or UNMARKED_AFTER_S since it was written when it has none (a checkout from before the marks may
    be using it unseen)."""
    try:
        return path.with_suffix(".used").stat().st_mtime > now - STALE_AFTER_S
    except FileNotFoundError:
        pass
    try:
        return path.stat().st_mtime > now - UNMARKED_AFTER_S
    except FileNotFoundError:
        return True  # gone meanwhile: another process pruned it


def _first_line(path: Path) -> str:
    try:
        with path.open(encoding="utf-8") as f:
            return f.readline().rstrip("\n")
    except OSError:
        return ""


def timed_first_call(name: str, t0: float) -> None:
    """Record the first call's compile (or cache load) time of module ``name``."""
    COMPILE_S.setdefault(name, time.perf_counter() - t0)
