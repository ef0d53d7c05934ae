"""tooluse: intrinsic motivations and planning in tool-use development (Seepanomwan et al. 2020)."""
from tooluse_cli.hookspecs import hookimpl

__version__ = "0.1.0"
__all__ = ["hookimpl", "__version__"]
