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
interpolate the model's ring vertices, piece by piece, over a parameter t of the run-out
(z = L - Ls + l·sin t, smooth in t where the depth's slope in z may not be). The shank is the
last ring swept straight up (degree 1 along z).

All patches of one zone share their z-direction knots, so neighbouring faces have identical
boundary curves (the cutting edge, the lines B, D, E, F); the fluted part and the neck meet
within the ring interpolation's error across the profile (2e-5 mm on the presets, the neck
split at the flute's C where the curvature jumps), inside the sewing tolerance (1e-4 mm).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model import edges, envelope, flute, section
from ..model.design import ToolDesign
from ..model.errors import DesignError
from ..model.solid import CLEARANCE, FLUTE, LAND, NECK, RAKE_FACE, REGION_NAMES, SHANK
from .nurbs import Spline, evaluate, interpolation, joined

DEFAULT_TOLERANCE = 0.005  # mm: largest distance of the B-rep from the model's sections
_FIT_SHARE = 0.1  # the z-direction interpolation may use this share of the tolerance
_MAX_LEVELS = 4096  # more interpolation levels than this: the tolerance is out of reach
_FLUTED_STEP = 0.2  # rad of lag plus meridian angle per level to start the fluted fit from
_NECK_STEP = 0.1  # rad of lag plus neck parameter t per level to start the neck fit from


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
    name : str
        Face name: region and tooth (1..n), e.g. ``"flute 2"``; neck and shank faces also
        name the profile piece below them, e.g. ``"neck 2 (flute)"``.
    """

    u: Spline
    v: Spline
    poles: np.ndarray
    weights: np.ndarray | None
    region: int
    name: str


@dataclass(frozen=True)
class ProfilePiece:
    """One piece of the section at the reference radius, in the tool frame (mm).

    ``joints`` are the piece's inner points where it is only tangent-continuous (the flute's
    C, where its two Bézier pieces meet and the curvature jumps), (j, 2).
    """

    spline: Spline
    poles: np.ndarray  # (k, 2)
    weights: np.ndarray | None
    region: int
    tooth: int
    joints: np.ndarray

    @property
    def name(self) -> str:
        """``"<region> <tooth>"``, e.g. ``"rake face 1"``."""
        return f"{REGION_NAMES[self.region]} {self.tooth}"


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
            joints = turned[4:5] if region == FLUTE else turned[:0]  # C, the shared pole
            pieces.append(ProfilePiece(spline, turned, weights, region, k + 1, joints))
    return pieces


def _sweep_functions(d: ToolDesign, s: np.ndarray) -> np.ndarray:
    """(a, b, z) of the fluted part at meridian arc lengths ``s`` (module docstring), (N, 3)."""
    z = envelope.z_at_meridian(d, s)
    scale = envelope.radius(d, z) / d.reference_radius
    psi = edges.lag_angle(d, z)
    return np.column_stack([scale * np.cos(psi), scale * np.sin(psi), z])


def _fitted(x0: float, x1: float, count: int, f, error, tol: float):
    """Interpolate ``f`` on ``count`` equal steps of [x0, x1], doubling until ``error`` <= tol.

    The error is measured halfway between the interpolation points, where it peaks.
    """
    while count <= _MAX_LEVELS:
        x = np.linspace(x0, x1, count + 1)
        fit = interpolation(x, f(x))
        mid = (x[:-1] + x[1:]) / 2
        if error(evaluate(*fit, mid), f(mid)) <= tol:
            return fit
        count *= 2
    raise DesignError(f"the CAD faces cannot meet {tol:g} mm; give a larger --tolerance", ())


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
        count = max(4, math.ceil((turn + bend) / _FLUTED_STEP))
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
            Patch(piece.spline, v, np.moveaxis(poles, 0, -1), weights, piece.region, piece.name)
        )
    return patches, pieces


def _runs(d: ToolDesign, pieces: list[ProfilePiece], tol: float) -> list[list[np.ndarray]]:
    """Polygon vertex indices of each profile piece, split at its joints (ends included)."""
    poly = flute.reference_polygon(d, tol)
    m = len(poly)

    def vertex(q):
        return int(np.argmin(np.linalg.norm(poly - q, axis=1)))

    runs = []
    for piece in pieces:
        i0, i1 = vertex(piece.poles[0]), vertex(piece.poles[-1])
        if (i1 - i0) % m > (i0 - i1) % m:
            i0, i1 = i1, i0
        cuts = sorted((vertex(q) - i0) % m for q in piece.joints)
        bounds = [0, *cuts, (i1 - i0) % m]
        pairs = zip(bounds[:-1], bounds[1:], strict=True)
        runs.append([(i0 + np.arange(a, b + 1)) % m for a, b in pairs])
    return runs


def _neck_z(d: ToolDesign, t: np.ndarray) -> np.ndarray:
    """z at the neck parameter t in [0, π/2]: L - Ls + l·sin t (l the run-out length, mm)."""
    return np.minimum(d.flute_end + d.neck_runout_length * np.sin(t), d.neck_end)


def neck_sweep(d: ToolDesign, ring_tol: float, tol: float) -> tuple[Spline, np.ndarray]:
    """Knots of the neck's z direction and the ring vertices (nv, M, 3) they interpolate.

    The parameter t (z = L - Ls + l·sin t) slows down toward the shank, where the wheel's
    arc may meet the surface at a right angle (run-out length = flute depth): there the depth
    falls like the square root of the distance to the shank, which is smooth in t.
    """
    t_end = math.pi / 2

    def rings(t):
        z = _neck_z(d, t)
        xy = section.rings(d, z, ring_tol)
        return np.concatenate([xy, np.broadcast_to(z[:, None, None], xy.shape[:2] + (1,))], -1)

    def error(approx, exact):
        return float(np.max(np.linalg.norm(approx - exact, axis=-1)))

    turn = abs(float(np.diff(edges.lag_angle(d, np.array([d.flute_end, d.neck_end])))[0]))
    count = max(8, math.ceil((turn + t_end) / _NECK_STEP))
    v, values = _fitted(0.0, t_end, count, rings, error, _FIT_SHARE * tol)
    return v, values


def _ring_patch(u_params, values, v: Spline, region: int, below: ProfilePiece) -> Patch:
    """Tensor-product interpolant of ring vertices already interpolated along v.

    ``u_params`` and ``values`` (nu_i, nv, 3) are lists, one per part between joints; the
    parts are interpolated apart and joined (C0 in u, like the profile itself).
    """
    u, poles = joined([interpolation(x, y) for x, y in zip(u_params, values, strict=True)])
    name = f"{REGION_NAMES[region]} {below.tooth} ({REGION_NAMES[below.region]})"
    return Patch(u, v, poles, None, region, name)


def neck_and_shank_patches(d: ToolDesign, pieces: list[ProfilePiece], tol: float) -> list[Patch]:
    """The neck faces (per profile piece) and the shank faces above them."""
    ring_tol = flute.PROFILE_TOLERANCE
    v_neck, neck_poles = neck_sweep(d, ring_tol, tol)  # (nv, M, 3): poles along v per vertex
    shank_rings = section.rings(d, [d.neck_end, d.shank_end], ring_tol)
    m = shank_rings.shape[1]
    shank_z = np.broadcast_to(np.array([[d.neck_end], [d.shank_end]])[..., None], (2, m, 1))
    shank = np.concatenate([shank_rings, shank_z], axis=-1)
    v_shank = Spline.bezier(1)
    ends = section.rings(d, [d.flute_end, d.neck_end], ring_tol)
    patches = []
    for piece, parts in zip(pieces, _runs(d, pieces, ring_tol), strict=True):
        # chord-length parameters, averaged over the flute profile below and the circle above
        run = np.concatenate([parts[0], *(p[1:] for p in parts[1:])])
        chord = np.linalg.norm(np.diff(ends[:, run], axis=1), axis=-1)
        chord = np.concatenate([[0.0], np.mean(np.cumsum(chord, 1) / chord.sum(1)[:, None], 0)])
        sizes = np.cumsum([0] + [len(p) - 1 for p in parts])
        u_params = [chord[a : b + 1] for a, b in zip(sizes[:-1], sizes[1:], strict=True)]
        for region, rows, v in ((NECK, neck_poles, v_neck), (SHANK, shank, v_shank)):
            values = [np.swapaxes(rows[:, p], 0, 1) for p in parts]
            patches.append(_ring_patch(u_params, values, v, region, piece))
    return patches
