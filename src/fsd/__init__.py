"""fsd: fast Stokesian dynamics of active suspensions of squirmers in shear.

Units: sphere radius a = 1, viscosity η = 1/(6π) (Stokes drag 6πηa = 1).
"""

from importlib.metadata import PackageNotFoundError, version

from .box import Box, PairList

try:
    __version__ = version("fsd")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"

__all__ = ["Box", "PairList", "__version__"]
