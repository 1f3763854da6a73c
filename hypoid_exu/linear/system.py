"""The 14-DOF linear time-invariant hypoid driveline model (eqs 16-21, corrected).

Coordinates (physical, SI; docs/conventions.md)::

    q = {w_E, x1, y1, z1, w_x1, w_y1, w_z1, w_o, x2, y2, z2, w_x2, w_y2, w_z2}

translations [m] and rotations [rad] of each body in its own frame S_l; w_E and w_o are
the engine and load rotations about the pinion and gear axes.  The paper's R-scaled
coordinates (eq. 19) multiply each rotation by its rotational radius; they are obtained
with :meth:`LinearSystem.scaled` as an explicit change of coordinates q_s = S q.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray

from ..design.spec import GearSetDesign
from ..errors import DesignError
from ..mesh.resolve import resolve_mesh_point
from ..mesh.vectors import MeshPoint, MeshVectors, mesh_vectors

__all__ = [
    "DOF_LABELS",
    "ENERGY_GROUPS",
    "LinearSystem",
    "build_linear_system",
    "modal_damping_matrix",
]

#: labels of the 14 coordinates, in order
DOF_LABELS: tuple[str, ...] = (
    "wE", "x1", "y1", "z1", "wx1", "wy1", "wz1",
    "wo", "x2", "y2", "z2", "wx2", "wy2", "wz2",
)
#: the seven strain-energy groups of Fig. 5, in order
ENERGY_GROUPS: tuple[str, ...] = (
    "pinion_translation", "gear_translation", "pinion_torsion", "gear_torsion",
    "pinion_bending", "gear_bending", "mesh",
)

_BODY = (slice(0, 7), slice(7, 14))
# body 1 with w_E, body 2 with w_o
_MIN_RADIUS = 1e-6  # [m] a rotational radius below this cannot be used for R-scaling


@dataclass(frozen=True, kw_only=True)
class LinearSystem:
    """M q'' + C q' + K q = f, with K = K_e (mesh) + K_b (supports and shafts).

    All matrices are 14×14 in the coordinates named by ``dof_labels`` (physical unless
    ``is_scaled``; R-scaled rotations are lengths R_j·w_j [m]).

    Parameters
    ----------
    mass : numpy.ndarray
        M [kg, kg m²].
    stiffness : numpy.ndarray
        K = K_e + K_b [N/m, N m/rad, N/rad].
    damping : numpy.ndarray
        C [N s/m, N m s/rad, N s/rad].
    mesh_stiffness_matrix : numpy.ndarray
        K_e = K_m v vᵀ, same units as K.
    support_stiffness_matrix : numpy.ndarray
        K_b of the bearings, bending supports and shafts, same units as K.
    energy_group_matrices : tuple of numpy.ndarray
        K_g of the seven groups of :data:`ENERGY_GROUPS` (they sum to K).
    v : numpy.ndarray
        (14,) mesh vector with δ = vᵀq (eq. 14) [-, m].
    mesh_stiffness : float
        K_m [N/m].
    mesh_damping : float
        C_m of the mesh spring [N s/m] (0 for "modal" damping).
    damping_model : str
        "stiffness_proportional" or "modal".
    beta : float
        β of stiffness-proportional damping C = βK [s] (0 for "modal").
    modal_damping_ratio : float
        ξ of "modal" damping [-] (0 otherwise).
    mesh : MeshVectors
        The mesh geometry the matrices were built from (physical, SI).
    scaling : numpy.ndarray
        (14,) diagonal of S: the rotational radius R_j [m] for rotations, 1 for
        translations.
    is_scaled : bool
        True in the paper's R-scaled coordinates (eq. 19).
    dof_labels : tuple of str
        Names of the 14 coordinates (:data:`DOF_LABELS`).
    design_name : str
        Name of the design.
    """

    mass: NDArray[np.float64]
    stiffness: NDArray[np.float64]
    damping: NDArray[np.float64]
    mesh_stiffness_matrix: NDArray[np.float64]
    support_stiffness_matrix: NDArray[np.float64]
    energy_group_matrices: tuple[NDArray[np.float64], ...]
    v: NDArray[np.float64]
    mesh_stiffness: float
    mesh_damping: float
    damping_model: str
    beta: float
    modal_damping_ratio: float
    mesh: MeshVectors
    scaling: NDArray[np.float64]
    is_scaled: bool = False
    dof_labels: tuple[str, ...] = field(default=DOF_LABELS)
    design_name: str = ""

    @property
    def n_dof(self) -> int:
        """Number of coordinates (14)."""
        return self.mass.shape[0]

    def body_slices(self) -> tuple[slice, slice]:
        """Index ranges of the two 7-DOF blocks (pinion with w_E, gear with w_o)."""
        return _BODY

    @property
    def can_scale(self) -> bool:
        """False when a rotational radius is ~0 (mesh point on an axis plane of a body)."""
        return bool(np.all(self.scaling >= _MIN_RADIUS))

    def scaled(self) -> LinearSystem:
        """The same system in the paper's R-scaled coordinates q_s = S q (eq. 19).

        Matrices transform as S⁻¹ A S⁻¹ and v as S⁻¹ v; frequencies, modal indices and
        energy fractions are unchanged.
        """
        if self.is_scaled:
            return self
        if np.any(self.scaling < _MIN_RADIUS):
            i = int(np.argmin(self.scaling))
            raise DesignError(
                f"R-scaling: rotational radius of {self.dof_labels[i]} is"
                f" {self.scaling[i] * 1e3:.3g} mm (mesh point on an axis plane of the body);"
                " expected > 1e-3 mm — use physical coordinates for this design"
            )
        return self._transformed(1.0 / self.scaling, is_scaled=True)

    def physical(self) -> LinearSystem:
        """The same system in physical coordinates (inverse of :meth:`scaled`)."""
        if not self.is_scaled:
            return self
        return self._transformed(self.scaling, is_scaled=False)

    def _transformed(self, d: NDArray[np.float64], *, is_scaled: bool) -> LinearSystem:
        """Coordinates q' = q / d: matrices A -> D A D, v -> D v with D = diag(d)."""
        t = lambda a: d[:, None] * a * d[None, :]  # noqa: E731
        return replace(
            self,
            mass=t(self.mass),
            stiffness=t(self.stiffness),
            damping=t(self.damping),
            mesh_stiffness_matrix=t(self.mesh_stiffness_matrix),
            support_stiffness_matrix=t(self.support_stiffness_matrix),
            energy_group_matrices=tuple(t(k) for k in self.energy_group_matrices),
            v=d * self.v,
            is_scaled=is_scaled,
        )


def _support_blocks(design: GearSetDesign) -> list[NDArray[np.float64]]:
    """Strain-energy group matrices 1-6 in physical coordinates (eqs 20-21, C6-C8)."""
    n = len(DOF_LABELS)
    groups = [np.zeros((n, n)) for _ in range(6)]
    for body, spec, off in ((0, design.pinion, 0), (1, design.gear, 7)):
        trans = groups[body]  # 1/2: translation supports, axial along the body's own y
        trans[off + 1, off + 1] = spec.lateral_stiffness  # x
        trans[off + 2, off + 2] = spec.axial_stiffness  # y (axis, A4)
        trans[off + 3, off + 3] = spec.lateral_stiffness  # z
        tors = groups[2 + body]  # 3/4: torsional shaft [k, -k; -k, k] on (w_E|w_o, w_y)
        k = spec.shaft_torsional_stiffness
        i, j = off, off + 5
        tors[i, i] += k
        tors[j, j] += k
        tors[i, j] -= k
        tors[j, i] -= k
        bend = groups[4 + body]  # 5/6: shaft-bearing tilt about both radial axes
        bend[off + 4, off + 4] = spec.bending_stiffness
        bend[off + 6, off + 6] = spec.bending_stiffness
    return groups


def modal_damping_matrix(mass: NDArray[np.float64], stiffness: NDArray[np.float64],
                         ratio: float) -> NDArray[np.float64]:
    """C = M Φ diag(2 ξ ω_r) Φᵀ M: constant modal damping ratio ξ on every elastic mode.

    Parameters
    ----------
    mass, stiffness : numpy.ndarray
        M [kg, kg m²] and K [N/m, N m/rad], symmetric, M positive definite.
    ratio : float
        Modal damping ratio ξ [-].

    Returns
    -------
    numpy.ndarray
        C [N s/m, N m s/rad], symmetric.
    """
    import scipy.linalg

    w2, phi = scipy.linalg.eigh(stiffness, mass)
    omega = np.sqrt(np.clip(w2, 0.0, None))
    mp = mass @ phi
    return (mp * (2.0 * ratio * omega)) @ mp.T


def build_linear_system(
    design: GearSetDesign,
    *,
    mesh_point: MeshPoint | None = None,
    simple_mesh: bool = False,
    scaled: bool = False,
    gear_frame_option: str = "a",
) -> LinearSystem:
    """Assemble M, K, C of the 14-DOF model of a design.

    Parameters
    ----------
    design : GearSetDesign
        The validated design (SI).
    mesh_point : MeshPoint, optional
        Effective mesh point [m] and unit normal in S_f; default from ``[mesh] source``.
    simple_mesh : bool
        Use the earlier simple model's normal (0, 0, ∓1) at the same point.
    scaled : bool
        Return the paper's R-scaled coordinates (eq. 19) instead of physical ones.
    gear_frame_option : str
        S_2 axes, "a" (default) or "b" (docs/conventions.md).

    Returns
    -------
    LinearSystem
        M [kg, kg m²], K [N/m, N m/rad], C [N s/m, ...] and the mesh vector v.
    """
    if mesh_point is None:
        mesh_point = resolve_mesh_point(design, simple=simple_mesh)
    elif simple_mesh:
        from ..mesh.vectors import simple_mesh_normal

        mesh_point = MeshPoint.from_values(mesh_point.position,
                                           simple_mesh_normal(design.mesh.side))
    mv = mesh_vectors(design, mesh_point, gear_frame_option=gear_frame_option)
    p, g = design.pinion, design.gear
    mass = np.diag([
        design.engine.inertia, p.mass, p.mass, p.mass,
        p.transverse_inertia, p.polar_inertia, p.transverse_inertia,
        design.load.inertia, g.mass, g.mass, g.mass,
        g.transverse_inertia, g.polar_inertia, g.transverse_inertia,
    ])
    km = design.mesh.stiffness
    v = mv.v
    k_mesh = km * np.outer(v, v)  # eq. 16/30: K_e = K_m v vᵀ
    groups = _support_blocks(design)
    k_support = sum(groups[1:], groups[0].copy())
    stiffness = k_mesh + k_support
    model = design.damping.model
    if model == "stiffness_proportional":
        beta = design.damping.beta
        damping = beta * stiffness
        c_mesh = beta * km
        ratio = 0.0
    else:
        beta = 0.0
        ratio = design.damping.ratio
        damping = modal_damping_matrix(mass, stiffness, ratio)
        c_mesh = 0.0
    scaling = np.concatenate(([mv.radii1[1]], np.ones(3), mv.radii1,
                              [mv.radii2[1]], np.ones(3), mv.radii2))
    system = LinearSystem(
        mass=mass,
        stiffness=stiffness,
        damping=damping,
        mesh_stiffness_matrix=k_mesh,
        support_stiffness_matrix=k_support,
        energy_group_matrices=tuple(groups) + (k_mesh,),
        v=v,
        mesh_stiffness=km,
        mesh_damping=c_mesh,
        damping_model=model,
        beta=beta,
        modal_damping_ratio=ratio,
        mesh=mv,
        scaling=scaling,
        design_name=design.name,
    )
    return system.scaled() if scaled else system
