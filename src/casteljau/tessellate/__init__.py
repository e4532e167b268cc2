"""Tessellation: the :class:`Mesh` and :class:`Polyline` value types and the tessellators
that produce them (:mod:`~casteljau.tessellate.uniform`)."""

from .adaptive import tessellate_adaptive, tessellate_view, triangle_bound
from .camera import Camera, look_at_matrix, orthographic_matrix, perspective_matrix
from .flatten import chord_bound, flatten, flatten_curves
from .mesh import Mesh, Polyline, TopologyReport
from .uniform import grid_faces, tessellate_curve, tessellate_surface

__all__ = [
    "Camera",
    "Mesh",
    "Polyline",
    "TopologyReport",
    "chord_bound",
    "flatten",
    "flatten_curves",
    "grid_faces",
    "look_at_matrix",
    "orthographic_matrix",
    "perspective_matrix",
    "tessellate_adaptive",
    "tessellate_curve",
    "tessellate_surface",
    "tessellate_view",
    "triangle_bound",
]
