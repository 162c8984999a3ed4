"""A NumPy implementation of the paper's least-squares kinematics, written from its
equations independently of spheredrive: the contact frames (eqs. 5-7) and
ω = argmin Σ c_i ‖Π_i ζ_i‖², ζ_i = ω × r q̂_i − v_i e_i (eqs. 8-15). The tests compare the
binding with it; python/bench/forward.py times it."""
import numpy as np


def frames(rollers):
    """q̂, η, e of each contact (paper eqs. 5-7), from angles in degrees."""
    t1 = np.radians([r["azimuth"] for r in rollers])
    t2 = np.radians([r["elevation"] for r in rollers])
    psi = np.radians([r.get("tilt", 0.0) for r in rollers])
    q = np.stack([np.cos(t2) * np.cos(t1), np.cos(t2) * np.sin(t1), np.sin(t2)], axis=1)
    x = np.stack([-np.sin(t1), np.cos(t1), np.zeros_like(t1)], axis=1)
    y = np.stack([-np.sin(t2) * np.cos(t1), -np.sin(t2) * np.sin(t1), np.cos(t2)], axis=1)
    eta = x * np.cos(psi)[:, None] + y * np.sin(psi)[:, None]
    e = np.cross(q, eta)
    return q, eta, e


def projections(rollers, e):
    """Π_i: the frictional part of a tangent slip (roller: all, omni: along e_i, support: none)."""
    out = []
    for r, ei in zip(rollers, e):
        kind = r.get("kind", "roller")
        out.append(np.eye(3) if kind == "roller" else np.outer(ei, ei) if kind == "omni" else np.zeros((3, 3)))
    return np.array(out)


def numpy_matrix(radius, rollers):
    """K of ω = argmin Σ c_i ‖Π_i ζ_i‖², ζ_i = ω × r q̂_i − v_i e_i: stacking the rows
    √c_i Π_i ζ_i = √c_i Π_i (−r [q̂_i]× ω − v_i e_i) gives ‖A ω − B v‖², so ω = A⁺ B v."""
    q, _, e = frames(rollers)
    p = projections(rollers, e)
    c = np.array([r.get("weight", 1.0) for r in rollers])
    n = len(rollers)
    cross = np.zeros((n, 3, 3))  # [q̂]× so that [q̂]× ω = q̂ × ω
    cross[:, 0, 1], cross[:, 0, 2], cross[:, 1, 2] = -q[:, 2], q[:, 1], -q[:, 0]
    cross -= cross.transpose(0, 2, 1)
    a = (np.sqrt(c)[:, None, None] * p @ (-radius * cross)).reshape(3 * n, 3)
    b = np.zeros((3 * n, n))
    for i in range(n):
        b[3 * i:3 * i + 3, i] = np.sqrt(c[i]) * p[i] @ e[i]
    return np.linalg.pinv(a) @ b


def numpy_forward(radius, rollers, v):
    """ω = K v and the slips Π_i ζ_i for rows v (n, N), all vectorised in NumPy."""
    q, _, e = frames(rollers)
    p = projections(rollers, e)
    omega = v @ numpy_matrix(radius, rollers).T
    zeta = np.cross(omega[:, None, :], radius * q[None, :, :]) - v[:, :, None] * e[None, :, :]
    return omega, np.einsum("ijk,nik->nij", p, zeta)
