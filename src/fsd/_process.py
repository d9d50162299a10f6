"""Process-wide settings that ``import fsd`` makes, before numba or pyFFTW load.

Both were measured on the 2-core development machine (bench/README.md); a
value the user has set in the environment is kept.

- ``OMP_WAIT_POLICY=PASSIVE``.  Two OpenMP runtimes share the cores: numba's
  threading layer and the one pyFFTW bundles.  With the default policy the
  idle threads of each spin after a parallel region and take the core the
  other runtime (or the serial code between regions) needs: one two-thread
  far-field apply at N = 1024 took a median 8.0 ms against 5.0 ms, one FSD
  solve 0.40-0.54 s against 0.23-0.29 s.  Both runtimes read the variable
  when they load.
- glibc's ``M_TOP_PAD`` raised to 1 GiB (``MALLOC_TOP_PAD_`` in the
  environment overrides it).  Every solve builds new operators; at large N
  their arrays are hundreds of MB, and with the default pad glibc hands the
  freed heap back to the kernel, so the next build faults every page in
  again.  On the development machine (a VM) that cost more than the
  arithmetic: building the near field at N = 16384 took 1.2 s instead of
  0.37-0.45 s, one step (build + solve) 7.1 s instead of 5.4 s.  The pad
  keeps up to 1 GiB of freed heap mapped; it costs no memory that was not
  in use a moment before.  Nothing changes at N ≤ 1024.
- ``NUMBA_CACHE_DIR``, only where numba could cache nowhere: an installation
  that cannot be written (its ``__pycache__`` directories) with a home
  directory that cannot be written either (numba's user-wide cache) made
  ``import fsd`` fail ("cannot cache function ...: no locator available").
  Then the compiled functions are cached in ``<temp dir>/fsd-numba-cache-<uid>``.
"""

from __future__ import annotations

import os
import sys

#: bytes of freed heap glibc keeps mapped (M_TOP_PAD)
TOP_PAD = 1 << 30
_M_TOP_PAD = -2  # mallopt parameter number (malloc.h)

#: what this module set: {"OMP_WAIT_POLICY": value, "M_TOP_PAD": bytes or None}
applied: dict = {}


def _wait_policy() -> None:
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    applied["OMP_WAIT_POLICY"] = os.environ["OMP_WAIT_POLICY"]


def _top_pad() -> None:
    applied["M_TOP_PAD"] = None
    if "MALLOC_TOP_PAD_" in os.environ or not sys.platform.startswith("linux"):
        return
    try:
        import ctypes
        import ctypes.util

        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        if libc.mallopt(_M_TOP_PAD, TOP_PAD) == 1:  # 1 on success
            applied["M_TOP_PAD"] = TOP_PAD
    except (OSError, AttributeError):  # no glibc (musl has no mallopt)
        pass


def _can_write(directory: str) -> bool:
    """True if a file can be made in ``directory`` (made if missing), as numba's locators test."""
    import tempfile

    try:
        os.makedirs(directory, exist_ok=True)
        with tempfile.TemporaryFile(dir=directory):
            pass
        return True
    except OSError:
        return False


def _numba_cache_dir() -> None:
    applied["NUMBA_CACHE_DIR"] = None
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    here = os.path.dirname(os.path.abspath(__file__))
    if _can_write(os.path.join(here, "kernels", "__pycache__")):
        return  # numba's in-tree cache, the usual case
    xdg = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    if _can_write(os.path.join(xdg, "numba")):
        return  # numba's user-wide cache
    import tempfile

    uid = os.getuid() if hasattr(os, "getuid") else "user"
    fallback = os.path.join(tempfile.gettempdir(), f"fsd-numba-cache-{uid}")
    if not _can_write(fallback):
        return
    os.environ["NUMBA_CACHE_DIR"] = fallback
    numba_config = sys.modules.get("numba.core.config")
    if numba_config is not None:  # numba was imported first: it read the variable already
        numba_config.CACHE_DIR = fallback
    applied["NUMBA_CACHE_DIR"] = fallback


_wait_policy()
_top_pad()
_numba_cache_dir()
