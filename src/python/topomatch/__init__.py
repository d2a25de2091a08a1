"""Topology Matching (Hilaga et al., SIGGRAPH 2001): Multiresolutional Reeb
Graphs, their similarity, corresponding parts and shape databases.

The functions and classes are those of the compiled module topomatch._core
(docs/python.md); topomatch.distributed indexes on a Dask cluster
(docs/scale.md)."""

from topomatch._core import *  # noqa: F401,F403 (the module's whole interface)
from topomatch._core import __version__  # noqa: F401
