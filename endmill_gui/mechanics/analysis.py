"""Everything the Cutting dock and ``endmill cut`` show for one tool and one cut.

`analyse` runs the force model over one revolution (`forces`), bends the tool under the slice
forces (`deflection`), finds the largest bending stress σ = |p·J⁻¹m| over the points p of the
actual section (M·c/I for a circle, c the farthest point from the neutral axis), the surface
form error left on the wall, the diameter of the solid cylinder that bends as much (against
the shop-floor 0.8·D), and, optionally, St Venant torsion (`torsion`): twist and shear stress.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..model import inertia
from ..model.design.tool import ToolDesign
from ..model.edges import curves as edges
from ..model.end import ball as ball_end
from ..model.end import sections as end_section
from ..model.section import cut as section
from . import deflection as bending
from . import torsion as torsion_module
from .beam import circle_beam, shear_coefficient
from .forces import CuttingForces, cutting_forces, revolution, right_handed
from .operation import Operation, check_fits

N_Z = 200  # heights along the stick-out
EFFECTIVE_DIAMETER = 0.8  # the shop-floor rule: a cylinder of 0.8·D (thesis ch. 1.4)


@dataclass(frozen=True)
class CutAnalysis:
    """Forces, deflection and stresses of one cut (N, mm, MPa, rad).

    Attributes
    ----------
    forces : CuttingForces
        Over one revolution.
    z : (Q,) ndarray
        Heights from the tip to the holder face (mm).
    deflection, cylinder_deflection : (Q, 2) ndarray
        Axis deflection x, y (mm) at the peak-force angle: the tool's and the 0.8·D cylinder's.
    tip_deflection : (A, 2) ndarray
        Deflection of the tip over the revolution (mm).
    stress : (Q,) ndarray
        Largest bending stress of each section at the peak-force angle (MPa).
    form_z, form_error : (K,) ndarray
        Heights of the engaged slices and the wall's form error there (mm): the tool's
        deflection away from the wall when the wall is generated (φ = 0 up, π down),
        positive = material left (undercut).
    equivalent_diameter : float
        Diameter of the solid cylinder whose tip bends as much under the same loads (mm).
    diameter : float
        The tool's D (mm).
    shear_stress : (Q,) ndarray or None
        Largest torsional shear stress at the peak torque (MPa); ``None`` without torsion.
    twist : float or None
        Twist of the tip against the holder at the peak torque (rad).
    """

    forces: CuttingForces
    z: np.ndarray
    deflection: np.ndarray
    cylinder_deflection: np.ndarray
    tip_deflection: np.ndarray
    stress: np.ndarray
    form_z: np.ndarray
    form_error: np.ndarray
    equivalent_diameter: float
    diameter: float
    shear_stress: np.ndarray | None = None
    twist: float | None = None

    @property
    def peak_force(self) -> float:
        """Largest resultant force over the revolution (N)."""
        return float(self.forces.resultant.max())

    @property
    def max_tip_deflection(self) -> float:
        """Largest |tip deflection| over the revolution (mm)."""
        return float(np.hypot(*self.tip_deflection.T).max())

    @property
    def max_stress(self) -> float:
        """Largest bending stress along the tool at the peak-force angle (MPa)."""
        return float(self.stress.max())

    @property
    def z_max_stress(self) -> float:
        """Where `max_stress` sits (mm)."""
        return float(self.z[int(np.argmax(self.stress))])

    @property
    def max_shear_stress(self) -> float | None:
        """Largest torsional shear stress along the tool at the peak torque (MPa)."""
        return None if self.shear_stress is None else float(self.shear_stress.max())

    @property
    def z_max_shear_stress(self) -> float | None:
        """Where `max_shear_stress` sits (mm)."""
        if self.shear_stress is None:
            return None
        return float(self.z[int(np.argmax(self.shear_stress))])

    @property
    def equivalent_ratio(self) -> float:
        """D_eq / D, to compare with the rule's 0.8."""
        return self.equivalent_diameter / self.diameter

    def summary(self) -> dict:
        """The key numbers as plain JSON values."""
        f = self.forces
        out = {
            "peak_force_N": self.peak_force,
            "mean_fx_N": float(f.fx.mean()),
            "mean_fy_N": float(f.fy.mean()),
            "mean_fz_N": float(f.fz.mean()),
            "peak_torque_Nm": float(np.abs(f.torque).max()),
            "mean_power_W": float(f.power.mean()),
            "max_tip_deflection_mm": self.max_tip_deflection,
            "max_form_error_mm": float(np.abs(self.form_error).max()),
            "max_bending_stress_MPa": self.max_stress,
            "z_max_bending_stress_mm": self.z_max_stress,
            # none (JSON null) when there is no tip deflection to match
            "equivalent_diameter_mm": _finite(self.equivalent_diameter),
            "equivalent_ratio": _finite(self.equivalent_ratio),
            "coefficients": dict(f.coefficients._asdict()),
        }
        if self.shear_stress is not None:
            out["max_shear_stress_MPa"] = self.max_shear_stress
            out["z_max_shear_stress_mm"] = self.z_max_shear_stress
            out["tip_twist_rad"] = float(self.twist)
        return out


def _bending_stress(d: ToolDesign, op: Operation, z, slice_z, loads) -> np.ndarray:
    """Largest |σ| = |(p − c)·J⁻¹ m| (MPa) over each section at ``z`` for tool-frame ``loads``.

    J (the centroidal 2×2 tensor), the centroid c and the vertices p are one section's: the
    fluted section's, or where the end's cuts clip it (`end.sections.is_clipped`) the clipped
    section's own rings (`end.sections.edges_along`, every piece where it falls apart).
    """
    # no section below the ground tool's lowest point (a ball's chisel, r_c²/(2R) above its
    # tip): the stress there is the lowest section's, where the moment is already ~0
    z = np.maximum(z, ball_end.lowest_z(d) + 1e-3)
    beam = bending.tool_beam(d, op, slice_z)
    m = beam.moment(beam.z_clamp - z, beam.z_clamp - slice_z, loads)  # (Q, 2)
    rec = inertia.along_z(d, z)
    clipped = (rec.zone == inertia.FLUTED) & np.array(
        [end_section.is_clipped(d, float(v)) for v in z], dtype=bool
    )
    stress = np.zeros(len(z))
    whole = ~clipped
    if whole.any():
        # p·g over the vertices p = R(ψ)·q of the sections turned by ψ: q·R(-ψ)g, helix-free q
        g, offset = _stress_gradient(rec[whole], m[whole])
        unturned, psi = section.unturned_rings(d, z[whole])
        cos, sin = np.cos(psi), np.sin(psi)
        hx, hy = cos * g[:, 0] + sin * g[:, 1], cos * g[:, 1] - sin * g[:, 0]
        stress[whole] = np.abs(
            unturned[..., 0] * hx[:, None] + unturned[..., 1] * hy[:, None] - offset[:, None]
        ).max(axis=1)
    if clipped.any():
        z0, z1 = end_section.edges_along(d, z[clipped])
        own = section.edge_properties(z0, z1)  # the same rings' moments
        solid = own.area > 0.0  # nothing left (the end plane): no stress
        g, offset = _stress_gradient(own[solid], m[clipped][solid])
        p = z0[solid]
        sigma = np.abs(p.real * g[:, :1] + p.imag * g[:, 1:] - offset[:, None]).max(axis=1)
        stress[np.flatnonzero(clipped)[solid]] = sigma
    return stress


def _stress_gradient(rec, m) -> tuple[np.ndarray, np.ndarray]:
    """g = J⁻¹ m (N/mm³, (Q, 2)) and c·g (MPa) of sections ``rec`` under moments ``m`` (N·mm).

    σ(p) = p·g − c·g at a point p of the section (c its centroid, J its centroidal tensor
    [[∫x², ∫xy], [∫xy, ∫y²]] about c).
    """
    ixc = rec.ix - rec.area * rec.cy**2
    iyc = rec.iy - rec.area * rec.cx**2
    ixyc = rec.ixy - rec.area * rec.cx * rec.cy
    det = ixc * iyc - ixyc**2
    gx = (ixc * m[:, 0] - ixyc * m[:, 1]) / det  # J⁻¹ m, J = [[iyc, ixyc], [ixyc, ixc]]
    gy = (iyc * m[:, 1] - ixyc * m[:, 0]) / det
    return np.stack([gx, gy], -1), rec.cx * gx + rec.cy * gy


def _finite(x: float) -> float | None:
    return x if math.isfinite(x) else None


def _equivalent_diameter(d, op, beam_nodes_z, slice_z, loads, target) -> float:
    """The cylinder diameter whose tip deflection under ``loads`` has length ``target``."""
    z_clamp = d.tip_z + op.stickout
    d0 = d.diameter
    cyl = circle_beam(
        z_clamp, z_clamp - beam_nodes_z, d0 / 2, op.elastic_modulus, op.shear_modulus,
        shear_coefficient(op.poisson_ratio),
    )  # fmt: skip
    bend, _, shear = cyl.nodes(z_clamp - slice_z, loads)
    b, s = bend[-1], shear[-1]  # the tip is the last node

    def excess(diameter):
        q = d0 / diameter
        return math.hypot(*(b * q**4 + s * q**2)) - target

    if target <= 0.0:
        return math.inf
    from scipy.optimize import brentq  # on first use: importing the mechanics stays cheap

    return brentq(excess, 1e-3 * d0, 1e3 * d0, xtol=1e-12 * d0)


def _never() -> bool:
    return False


def analyse(
    d: ToolDesign,
    op: Operation,
    n_angles: int = 360,
    n_z: int = N_Z,
    torsion: bool = True,
    stop: Callable[[], bool] = _never,
) -> CutAnalysis | None:
    """`CutAnalysis` of the cut ``op`` with the tool ``d`` (module docstring).

    ``torsion=False`` skips the finite-element torsion analysis (seconds for a new section
    shape; the GUI runs it on a worker). ``None`` if ``stop()`` turned true before one of its
    parts (the forces; the deflections; the stress, at most about 30 ms apart): the analysis
    is no longer wanted (its run's stop token, set by the GUI's `jobs.Slot`).
    """
    check_fits(d, op)
    d_right, sign = right_handed(d)
    flip = np.array([1.0, sign])
    if stop():
        return None
    f = cutting_forces(d_right, op, revolution(n_angles))
    peak = f.peak_index
    z_clamp = d.tip_z + op.stickout
    z = np.linspace(d.tip_z, z_clamp, n_z)
    beam = bending.tool_beam(d_right, op, f.slice_z)
    # 1. tip and wall deflection from the compliance of the slices, any angle at once
    probe = np.concatenate([[d.tip_z], f.slice_z])
    c = beam.compliance(probe, f.slice_z)  # tool frame
    if stop():
        return None
    body = bending.slice_loads(f)  # (A, K, 2) tool frame
    # Σ_k C[k]·F_k as one matrix product over (k, d) (einsum took 60 times as long)
    tip = body.reshape(len(body), -1) @ c[0].transpose(0, 2, 1).reshape(-1, 2)
    tip = bending.turned(tip, np.pi / 2 - f.angles)
    wall = 0.0 if op.mode == "up" else math.pi
    form_angles = wall + edges.lag_angle(d_right, f.slice_z)
    fw = cutting_forces(d_right, op, form_angles)
    q = len(probe) - 1
    uw = np.matmul(
        c[1:].transpose(0, 2, 1, 3).reshape(q, 2, -1), bending.slice_loads(fw).reshape(q, -1, 1)
    )[..., 0]
    uw = bending.turned(uw[:, None, :], np.pi / 2 - fw.angles)[:, 0, :]
    form = uw[:, 1] if op.mode == "down" else -uw[:, 1]
    # 2. along z at the peak angle: the tool, the 0.8·D cylinder and the bending stress
    f_peak = cutting_forces(d_right, op, f.angles[[peak]])
    u = bending.tool_deflection(d_right, op, f_peak, z)[0]
    u_cyl = bending.cylinder_deflection(d_right, op, f_peak, z, EFFECTIVE_DIAMETER * d.diameter)[0]
    if stop():
        return None
    stress = _bending_stress(d_right, op, z, f.slice_z, body[peak])
    nodes_z = bending.node_z(d_right, z_clamp, f.slice_z)
    d_eq = _equivalent_diameter(
        d_right, op, nodes_z, f.slice_z, body[peak], float(np.hypot(*tip[peak]))
    )
    mirrored = CuttingForces(
        **{**f.__dict__, "fy": sign * f.fy, "torque": sign * f.torque,
           "slice_fy": sign * f.slice_fy, "slice_torque": sign * f.slice_torque}
    )  # fmt: skip
    result = CutAnalysis(
        forces=mirrored,
        z=z,
        deflection=u * flip,
        cylinder_deflection=u_cyl * flip,
        tip_deflection=tip * flip,
        stress=stress,
        form_z=f.slice_z,
        form_error=form,
        equivalent_diameter=d_eq,
        diameter=d.diameter,
    )
    return with_torsion(d, op, result, stop) if torsion else result


def with_torsion(
    d: ToolDesign, op: Operation, a: CutAnalysis, stop: Callable[[], bool] = _never
) -> CutAnalysis | None:
    """``a`` with St Venant torsion at the peak torque: shear stress along z and tip twist.

    The torque carried at z is that of the slices below it; twist = ∫ T / (G J) dz from the
    holder face to the tip (trapezoid rule on ``a.z``). Needs the finite elements of the
    reference section and the neck's sections (`torsion.reference_torsion`,
    `torsion.neck_torsion`: seconds each for a new section shape, cached on the shape).
    ``None`` if ``stop()`` turned true before one of them (`torsion.solve_sections`).
    """
    d_right, _ = right_handed(d)
    if not torsion_module.solve_sections(d_right, stop):
        return None
    f = a.forces
    peak = int(np.argmax(np.abs(f.torque)))
    per_slice = f.slice_torque[peak]  # N·mm, sign of the tool's own hand
    carried = (per_slice[None, :] * (f.slice_z[None, :] < a.z[:, None])).sum(axis=1)
    # above the ground tool's lowest point (`_bending_stress`): a ball's J is 0 at its tip,
    # where nothing is carried (0/0)
    j, tau = torsion_module.along_z(d_right, np.maximum(a.z, ball_end.lowest_z(d) + 1e-3))
    rate = carried / (op.shear_modulus * j)
    twist = float(np.sum(0.5 * (rate[1:] + rate[:-1]) * np.diff(a.z)))
    return dataclasses.replace(a, shear_stress=np.abs(carried) * tau, twist=twist)
