"""Kinematics against a NumPy implementation of the paper's equations, round trips through
the exact drive, and the GIL released while Rust computes."""
import threading
import time

import numpy as np
import pytest

import spheredrive
from reference import frames, numpy_forward, numpy_matrix

LAYOUTS = {
    "pattern IV": (0.1, [{"azimuth": a, "elevation": 30} for a in (30, 150, 270)]),
    "tilted four": (0.12, [{"azimuth": 45 + 90 * k, "elevation": 25, "tilt": 20} for k in range(4)]),
    "mixed kinds and weights": (
        0.1,
        [
            {"azimuth": 0, "elevation": 30, "tilt": 10, "weight": 2.0},
            {"azimuth": 120, "elevation": 20, "tilt": -15, "kind": "omni"},
            {"azimuth": 240, "elevation": 35, "tilt": 5, "weight": 0.5},
            {"azimuth": 60, "elevation": -40, "kind": "support"},
        ],
    ),
    "one roller (rank deficient)": (0.1, [{"azimuth": 17, "elevation": 11, "tilt": 23}]),
}


def kinematics(name):
    radius, rollers = LAYOUTS[name]
    return spheredrive.Kinematics(spheredrive.Layout(radius, rollers)), radius, rollers


@pytest.mark.parametrize("name", LAYOUTS)
def test_matrix_equals_numpy(name):
    kin, radius, rollers = kinematics(name)
    k = kin.matrix()
    assert k.shape == (3, len(rollers))
    np.testing.assert_allclose(k, numpy_matrix(radius, rollers), rtol=0, atol=1e-12)


@pytest.mark.parametrize("name", LAYOUTS)
def test_forward_on_1e5_rows_equals_numpy(name):
    kin, radius, rollers = kinematics(name)
    v = np.random.default_rng(7).uniform(-2.0, 2.0, size=(100_000, len(rollers)))
    omega, slip = kin.forward(v)
    want_omega, want_slip = numpy_forward(radius, rollers, v)
    assert omega.shape == (100_000, 3) and slip.shape == (100_000, len(rollers), 3)
    # |v| ≤ 2 m/s, |ω| ≲ 100 rad/s: 1e-12 absolute is round-off of both implementations.
    np.testing.assert_allclose(omega, want_omega, rtol=0, atol=1e-12)
    np.testing.assert_allclose(slip, want_slip, rtol=0, atol=1e-12)


def test_forward_one_row_and_other_layouts_of_input():
    kin, radius, rollers = kinematics("tilted four")
    v = np.array([[0.3, -0.2, 0.5, 0.1], [1.0, 0.0, -1.0, 0.25]])
    omega, slip = kin.forward(v)
    w1, s1 = kin.forward(v[1])
    assert w1.shape == (3,) and s1.shape == (4, 3)
    np.testing.assert_array_equal(w1, omega[1])
    np.testing.assert_array_equal(s1, slip[1])
    # Lists, integers and strided (non-contiguous) arrays are accepted.
    np.testing.assert_array_equal(kin.forward(v.tolist())[0], omega)
    np.testing.assert_array_equal(kin.forward([1, 0, -1, 0])[0], kin.forward([1.0, 0.0, -1.0, 0.0])[0])
    wide = np.zeros((2, 8))
    wide[:, ::2] = v
    np.testing.assert_array_equal(kin.forward(wide[:, ::2])[0], omega)
    np.testing.assert_array_equal(kin.forward(np.asfortranarray(v))[0], omega)
    for bad in (np.zeros(3), np.zeros((2, 5)), np.zeros((2, 4, 1))):
        with pytest.raises(ValueError, match=r"v must have shape \(4,\) or \(n, 4\)"):
            kin.forward(bad)


def test_forward_into_given_arrays():
    kin, _, _ = kinematics("tilted four")
    v = np.random.default_rng(2).normal(size=(10_000, 4))
    want = kin.forward(v)
    out = (np.empty((10_000, 3)), np.empty((10_000, 4, 3)))
    got = kin.forward(v, out=out)
    assert got[0] is out[0] and got[1] is out[1]
    np.testing.assert_array_equal(out[0], want[0])
    np.testing.assert_array_equal(out[1], want[1])
    one = (np.empty(3), np.empty((4, 3)))
    kin.forward(v[7], out=one)
    np.testing.assert_array_equal(one[0], want[0][7])
    with pytest.raises(ValueError, match=r"out omega must be a C-contiguous float64 array of shape \[10000, 3\]"):
        kin.forward(v, out=(np.empty((10_000, 4)), out[1]))
    with pytest.raises(ValueError, match="out slip must be a C-contiguous"):
        kin.forward(v, out=(out[0], np.empty((4, 3, 10_000)).transpose(2, 0, 1)))
    with pytest.raises(TypeError):
        kin.forward(v, out=(out[0].astype(np.float32), out[1]))
    same = np.empty((1, 12))
    with pytest.raises(ValueError, match="out"):
        kin.forward(v[:1], out=(same[:, :3], same.reshape(1, 4, 3)))


def test_slip_is_the_papers_zeta():
    kin, radius, rollers = kinematics("pattern IV")
    q, _, e = frames(rollers)
    v = np.array([0.2, -0.7, 0.4])
    omega, slip = kin.forward(v)
    np.testing.assert_allclose(slip, np.cross(omega, radius * q) - v[:, None] * e, atol=1e-15)


def relative_miss(kin, omega):
    return np.linalg.norm(kin.forward(kin.exact_speeds(omega))[0] - omega, axis=-1) / np.linalg.norm(omega, axis=-1)


def test_exact_speeds_then_forward_returns_omega():
    kin, _, _ = kinematics("tilted four")
    assert kin.undetermined_directions().shape == (0, 3)
    omega = np.random.default_rng(3).normal(size=(10_000, 3))
    v = kin.exact_speeds(omega)
    assert v.shape == (10_000, len(kin))
    np.testing.assert_allclose(kin.forward(v)[0], omega, rtol=0, atol=1e-12)
    np.testing.assert_allclose(kin.forward(kin.exact_speeds(omega[5]))[0], omega[5], rtol=0, atol=1e-12)
    assert relative_miss(kin, 1e3 * omega).max() < 1e-12


def test_exact_speeds_round_trip_scales_with_the_condition_of_k():
    # σ_max / σ_min of K is 167 here (an omniwheel, a support, unequal weights): the round trip
    # is exact up to round-off amplified by it.
    kin, _, _ = kinematics("mixed kinds and weights")
    s = np.linalg.svd(kin.matrix(), compute_uv=False)
    omega = np.random.default_rng(3).normal(scale=10.0, size=(10_000, 3))
    assert relative_miss(kin, omega).max() < 1e-12 * s[0] / s[-1]


def test_exact_speeds_on_a_rank_two_layout_return_the_travel():
    # Pattern IV (ψ = 0) cannot spin the sphere: K has rank 2; every travel ω (ω_z = 0) is held.
    kin, radius, rollers = kinematics("pattern IV")
    omega = np.random.default_rng(5).normal(size=(1000, 3))
    omega[:, 2] = 0.0
    np.testing.assert_allclose(kin.forward(kin.exact_speeds(omega))[0], omega, rtol=0, atol=1e-12)


def test_tangent_speeds_are_the_papers():
    kin, radius, rollers = kinematics("mixed kinds and weights")
    _, eta, _ = frames(rollers)
    drive = np.array([r.get("kind", "roller") != "support" for r in rollers])
    omega = np.array([[1.0, -2.0, 0.5], [0.0, 3.0, -1.0]])
    np.testing.assert_allclose(kin.tangent_speeds(omega), -radius * (omega @ eta.T) * drive, atol=1e-15)


def test_exact_speeds_slip_least():
    # Exact speeds give ω = ω_d with the least Σ c_i ‖Π_i ζ_i‖²: a change of the speeds that
    # keeps ω (the null space of K) only adds slip.
    kin, radius, rollers = kinematics("tilted four")
    v = kin.exact_speeds([1.0, -2.0, 0.5])
    k = kin.matrix()
    null = np.linalg.svd(k)[2][np.linalg.matrix_rank(k):]
    c = np.array([r.get("weight", 1.0) for r in rollers])

    def power(v):
        return float((c * (kin.forward(v)[1] ** 2).sum(axis=1)).sum())

    for d in null:
        for step in (1e-3, -1e-3):
            assert power(v + step * d) > power(v)


def test_gil_is_released_while_rust_computes():
    kin, _, _ = kinematics("tilted four")
    v = np.random.default_rng(1).normal(size=(2_000_000, 4))
    count, stop = [0], threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    thread = threading.Thread(target=spin)
    thread.start()
    time.sleep(0.05)
    before = count[0]
    start = time.perf_counter()
    kin.forward(v)
    elapsed = time.perf_counter() - start
    during = count[0] - before
    stop.set()
    thread.join()
    # With the GIL held the other thread would not run at all during the call.
    assert during > 1000, f"{during} increments in {elapsed:.3f} s"


def test_layout_constructors_and_validation():
    layout = spheredrive.Layout.symmetric(0.1, 3, 30, 30, tilt=5, kind="omni", weight=2)
    assert layout.radius == 0.1 and len(layout) == 3
    assert layout.rollers == [
        {"kind": "omni", "azimuth": a, "elevation": 30.0, "tilt": 5.0, "weight": 2.0} for a in (30.0, 150.0, 270.0)
    ]
    same = spheredrive.Layout(0.1, layout.rollers)
    np.testing.assert_allclose(spheredrive.Kinematics(same).matrix(), spheredrive.Kinematics(layout).matrix(), atol=1e-12)
    bad = [
        ((0.0, [{"azimuth": 0, "elevation": 0}]), "radius must be > 0 m"),
        ((0.1, []), "rollers is empty"),
        ((0.1, [{"azimuth": 0, "elevation": 95}]), r"rollers\[0\].elevation must be within \[-90, 90\]"),
        ((0.1, [{"azimuth": 0}]), r"rollers\[0\]: missing field `elevation`"),
        ((0.1, [{"azimuth": 0, "elevation": 0, "tlt": 3}]), "unknown field `tlt`"),
        ((0.1, [{"azimuth": 0, "elevation": 0, "kind": "wheel"}]), "kind `wheel` is unknown; allowed: roller, omni, support"),
        ((0.1, [{"azimuth": 0, "elevation": 0, "weight": -1}]), "weight must be >= 0"),
        ((0.1, [{"azimuth": float("nan"), "elevation": 0}]), "azimuth must be a finite number"),
    ]
    for args, message in bad:
        with pytest.raises(ValueError, match=message):
            spheredrive.Layout(*args)
    with pytest.raises(ValueError, match="count must be within"):
        spheredrive.Layout.symmetric(0.1, 0, 0, 10)
