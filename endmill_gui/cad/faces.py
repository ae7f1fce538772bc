"""The faces of the tool body as B-spline patches in numpy: poles, weights, knots, names.

The section of the fluted part at meridian arc length s is the reference section scaled by
S = r(z)/R_K and turned by ψ(z) (thesis eq. 4.37): a point p of the profile goes to
(a·p_x - b·p_y, b·p_x + a·p_y, z) with a = S·cos ψ, b = S·sin ψ, linear in p. So each
piece of the profile (the lines AB, DE, EF and the flute's two rational quartic Bézier
pieces, eq. 3.8-3.16) sweeps into a rational tensor-product surface that is exact in the
profile direction: its poles are the profile's poles mapped by the B-spline interpolants of
a(s), b(s), z(s), its weights the profile's weights. Only those three functions of s are
approximated, to well under the tolerance; the torus and the cone are interpolated apart and
joined (the meridian's curvature jumps at the tangency).

The neck's sections (`section.rings`) are no similarity of the profile: there the faces
interpolate the model's ring vertices, piece by piece, over the wheel angle β of the run-out
(z = L - Ls + Rw·sin β is smooth in β where the depth's slope in z is not). The shank is the
last ring swept straight up (degree 1 along z).

All patches of one zone share their z-direction knots, so neighbouring faces have identical
boundary curves (the cutting edge, the lines B, D, E, F); the fluted part and the neck meet
within the ring interpolation's error (about 1e-7 mm), well inside the sewing tolerance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model import edges, envelope, flute, section
from ..model.design import ToolDesign
from ..model.solid import CLEARANCE, FLUTE, LAND, NECK, RAKE_FACE, SHANK
from .nurbs import Spline, evaluate, interpolation, joined

DEFAULT_TOLERANCE = 0.005  # mm: largest distance of the B-rep from the model's sections
_FIT_SHARE = 0.1  # the z-direction interpolation may use this share of the tolerance
_MAX_LEVELS = 4096


@dataclass(frozen=True)
class Patch:
    """One face of the body: a B-spline patch and its name.

    Attributes
    ----------
    u, v : Spline
        Knots of the profile direction and of the z direction.
    poles : (nu, nv, 3) ndarray
        Control points (mm).
    weights : (nu, nv) ndarray or None
        Rational weights (None: polynomial).
    region : int
        Index into `solid.REGION_NAMES`.
    tooth : int
        Tooth (gap) number 1..n, 0 for the faces that belong to no tooth.
    """

    u: Spline
    v: Spline
    poles: np.ndarray
    weights: np.ndarray | None
    region: int
    tooth: int


@dataclass(frozen=True)
class ProfilePiece:
    """One piece of the section at the reference radius, in the tool frame (mm)."""

    spline: Spline
    poles: np.ndarray  # (k, 2)
    weights: np.ndarray | None
    region: int
    tooth: int


def profile_pieces(d: ToolDesign) -> list[ProfilePiece]:
    """The exact section at R_K as lines and rational B-splines, gap by gap, in polygon order.

    Tooth k's gap is tooth 0's (`flute.profile`) turned as `flute.labelled_reference_polygon`
    turns it; each gap runs A → B (rake face), B → C → D (flute), D → E (clearance), E → F
    (land); zero-length lines are left out.
    """
    prof = flute.profile(d)
    flip = np.array([1.0, prof.mirror])  # back to the thesis frame, turned there
    p = {k: v * flip for k, v in prof.points.items()}
    (c1, w1), (c2, w2) = prof.pieces()
    flute_poles = np.vstack([c1, c2[1:]]) * flip
    flute_weights = np.concatenate([w1, w2[1:]])
    gap = [
        (Spline.bezier(1), np.array([p["A"], p["B"]]), None, RAKE_FACE),
        (Spline.bezier(4, 2), flute_poles, flute_weights, FLUTE),
        (Spline.bezier(1), np.array([p["D"], p["E"]]), None, CLEARANCE),
        (Spline.bezier(1), np.array([p["E"], p["F"]]), None, LAND),
    ]
    spacing = 2 * math.pi / d.flutes
    pieces = []
    for k in range(d.flutes):
        for spline, poles, weights, region in gap:
            if np.linalg.norm(poles[-1] - poles[0]) <= 1e-12:
                continue
            turned = edges.turned(poles, k * spacing)
            if d.hand == "right":
                turned = turned * np.array([1.0, -1.0])
            pieces.append(ProfilePiece(spline, turned, weights, region, k + 1))
    return pieces


def _sweep_functions(d: ToolDesign, s: np.ndarray) -> np.ndarray:
    """(a, b, z) of the fluted part at meridian arc lengths ``s`` (module docstring), (N, 3)."""
    z = envelope.z_at_meridian(d, s)
    scale = envelope.radius(d, z) / d.reference_radius
    psi = edges.lag_angle(d, z)
    return np.column_stack([scale * np.cos(psi), scale * np.sin(psi), z])


def _fitted(x0: float, x1: float, count: int, f, error, tol: float):
    """Interpolate ``f`` on ``count`` equal steps of [x0, x1], doubling until ``error`` <= tol."""
    while True:
        x = np.linspace(x0, x1, count + 1)
        fit = interpolation(x, f(x))
        mid = (x[:-1] + x[1:]) / 2
        approx = evaluate(*fit, mid)
        if error(approx, f(mid)) <= tol or count >= _MAX_LEVELS:
            return fit
        count *= 2


def fluted_sweep(d: ToolDesign, tol: float) -> tuple[Spline, np.ndarray]:
    """Knots and poles (nv, 3) of (a, b, z) over the meridian, torus and cone joined."""
    s_torus, s_cone = envelope.meridian_length(d)
    rk = d.reference_radius

    def error(approx, exact):
        diff = approx - exact
        return float(np.max(rk * np.hypot(diff[:, 0], diff[:, 1]) + np.abs(diff[:, 2])))

    parts = []
    for s0, s1 in ((0.0, s_torus), (s_torus, s_torus + s_cone)):
        if s1 - s0 <= 1e-12:
            continue
        turn = abs(float(np.diff(edges.lag_angle(d, envelope.z_at_meridian(d, [s0, s1])))[0]))
        bend = (s1 - s0) / d.corner_radius if s1 <= s_torus + 1e-12 else 0.0
        count = max(4, math.ceil((turn + bend) / 0.2))
        parts.append(
            _fitted(s0, s1, count, lambda x: _sweep_functions(d, x), error, _FIT_SHARE * tol)
        )
    return joined(parts)


def fluted_patches(d: ToolDesign, tol: float) -> tuple[list[Patch], list[ProfilePiece]]:
    """The faces of the fluted part, one per profile piece per tooth (module docstring)."""
    v, abz = fluted_sweep(d, tol)
    a, b, z = abz[:, 0], abz[:, 1], abz[:, 2]
    pieces = profile_pieces(d)
    patches = []
    for piece in pieces:
        x, y = piece.poles[:, 0, None], piece.poles[:, 1, None]
        poles = np.stack([a * x - b * y, b * x + a * y, np.broadcast_to(z, x.shape[:1] + z.shape)])
        weights = None
        if piece.weights is not None:
            weights = np.repeat(piece.weights[:, None], len(z), axis=1)
        patches.append(
            Patch(piece.spline, v, np.moveaxis(poles, 0, -1), weights, piece.region, piece.tooth)
        )
    return patches, pieces


def _runs(d: ToolDesign, pieces: list[ProfilePiece], tol: float) -> list[np.ndarray]:
    """Polygon vertex indices of each profile piece (start and end vertex included)."""
    poly = flute.reference_polygon(d, tol)
    m = len(poly)
    runs = []
    for piece in pieces:
        i0, i1 = (int(np.argmin(np.linalg.norm(poly - q, axis=1))) for q in piece.poles[[0, -1]])
        if (i1 - i0) % m > (i0 - i1) % m:
            i0, i1 = i1, i0
        runs.append((i0 + np.arange((i1 - i0) % m + 1)) % m)
    return runs


def _neck_z(d: ToolDesign, beta: np.ndarray) -> np.ndarray:
    """z at wheel angle β of the run-out (mm)."""
    return np.minimum(d.flute_end + section.wheel_radius(d) * np.sin(beta), d.neck_end)


def neck_sweep(d: ToolDesign, ring_tol: float, tol: float) -> tuple[Spline, np.ndarray]:
    """Knots of the neck's z direction and the ring vertices (nv, M, 3) they interpolate."""
    rw = section.wheel_radius(d)
    beta_end = math.asin(min(1.0, d.neck_runout_length / rw))

    def rings(beta):
        z = _neck_z(d, beta)
        xy = section.rings(d, z, ring_tol)
        return np.concatenate([xy, np.broadcast_to(z[:, None, None], xy.shape[:2] + (1,))], -1)

    def error(approx, exact):
        return float(np.max(np.linalg.norm(approx - exact, axis=-1)))

    turn = abs(float(np.diff(edges.lag_angle(d, np.array([d.flute_end, d.neck_end])))[0]))
    count = max(8, math.ceil((turn + beta_end) / 0.1))
    v, values = _fitted(0.0, beta_end, count, rings, error, _FIT_SHARE * tol)
    return v, values


def _ring_patch(u_params, values, v: Spline, region: int, tooth: int) -> Patch:
    """Tensor-product interpolant of ring vertices (nu, nv, 3) already interpolated along v."""
    u, poles = interpolation(u_params, values)
    return Patch(u, v, poles, None, region, tooth)


def neck_and_shank_patches(d: ToolDesign, pieces: list[ProfilePiece], tol: float) -> list[Patch]:
    """The neck faces (per profile piece) and the shank faces above them."""
    ring_tol = flute.PROFILE_TOLERANCE
    v_neck, neck_poles = neck_sweep(d, ring_tol, tol)  # (nv, M, 3): poles along v per vertex
    shank_rings = section.rings(d, [d.neck_end, d.shank_end], ring_tol)
    m = shank_rings.shape[1]
    shank_z = np.broadcast_to(np.array([[d.neck_end], [d.shank_end]])[..., None], (2, m, 1))
    shank = np.concatenate([shank_rings, shank_z], axis=-1)
    v_shank = Spline.bezier(1)
    poly = flute.reference_polygon(d, ring_tol)
    patches = []
    for piece, run in zip(pieces, _runs(d, pieces, ring_tol), strict=True):
        pts = poly[run]
        pts = np.vstack([pts[:-1], pts[-1:]])
        chord = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
        u_params = chord / chord[-1]
        patches.append(
            _ring_patch(u_params, np.swapaxes(neck_poles[:, run], 0, 1), v_neck, NECK, piece.tooth)
        )
        patches.append(
            _ring_patch(u_params, np.swapaxes(shank[:, run], 0, 1), v_shank, SHANK, piece.tooth)
        )
    return patches
