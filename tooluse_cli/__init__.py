"""tooluse: intrinsic motivations and planning in tool-use development (Seepanomwan et al. 2020)."""

# Before anything here imports numpy: the portable kernels' environment (tooluse_cli/kernels.py).
from tooluse_cli import kernels as _kernels

_kernels.pin()

from tooluse_cli.hookspecs import hookimpl  # noqa: E402

__version__ = "0.1.0"
__all__ = ["hookimpl", "__version__"]
