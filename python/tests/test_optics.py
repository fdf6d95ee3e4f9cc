"""snell.optics against the Rust results (the `snell optics` CLI bit for bit; the same operations in
numpy as a bindings check) and against physics written independently here: Fresnel's sine and tangent
laws, transmission from the amplitude coefficients, broadcasting, dtypes, TIR masks, unit refracted
vectors, Snell's law."""

from __future__ import annotations

import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from snell import optics

ROOT = Path(__file__).resolve().parents[2]
PAIRS = [(1.0, 1.5), (1.5, 1.0), (1.0, 1.33), (1.33, 1.0), (1.0, 5.0), (2.4, 1.2), (1.2, 1.2)]


def snell_cli() -> Path:
    """The `snell` binary: `SNELL_BIN`, else a built one in target/, else built here with cargo."""
    env = os.environ.get("SNELL_BIN")
    if env:
        assert Path(env).is_file(), f"SNELL_BIN={env} is not a file"
        return Path(env)
    candidates = [ROOT / "target" / "release" / "snell", ROOT / "target" / "debug" / "snell"]
    found = next((p for p in candidates if p.is_file()), None)
    if found is None:
        subprocess.run(["cargo", "build", "-p", "snell-cli"], cwd=ROOT, check=True)
        found = ROOT / "target" / "debug" / "snell"
    return found


def bits(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a)
    return a.view(np.uint32 if a.dtype == np.float32 else np.uint64)


def assert_bits(a, b):
    a, b = np.asarray(a), np.asarray(b)
    assert a.dtype == b.dtype and a.shape == b.shape
    np.testing.assert_array_equal(bits(a), bits(b))


# ----------------------------------------------------------------------------------------------
# The Rust crate's results, bit for bit.


@pytest.mark.parametrize("eta1,eta2", PAIRS)
def test_fresnel_matches_the_rust_cli_bit_for_bit(eta1, eta2):
    exe = snell_cli()
    out = subprocess.run(
        [str(exe), "optics", "--eta1", repr(eta1), "--eta2", repr(eta2), "--theta", "0:90:0.25", "--format", "json"],
        check=True, capture_output=True, text=True,
    ).stdout
    table = json.loads(out)
    rows = table["rows"]
    # Python's math.radians/cos are Rust's to_radians/cos: the same constant, the same libm.
    cos_i = np.array([math.cos(math.radians(r["theta_i_deg"])) for r in rows])
    for column, model in [("r", "exact"), ("r_s", "s"), ("r_p", "p"), ("schlick", "schlick"), ("schlick2", "schlick2")]:
        expected = np.array([float(r[column]) for r in rows])
        assert_bits(optics.fresnel(cos_i, eta1, eta2, model=model), expected)
    assert_bits(optics.transmittance(cos_i, eta1, eta2), np.array([float(r["t"]) for r in rows]))
    # The TIR column agrees with refract's mask for the same angles.
    theta = np.radians([r["theta_i_deg"] for r in rows])
    i = np.stack([np.sin(theta), -np.cos(theta), np.zeros_like(theta)], -1)
    _, tir = optics.refract(i, [0.0, 1.0, 0.0], eta1, eta2)
    np.testing.assert_array_equal(tir, [r["tir"] for r in rows])
    crit = optics.critical_angle(eta1, eta2)
    if table["critical_angle_deg"] is None:
        assert np.isnan(crit)
    else:
        assert math.degrees(crit) == table["critical_angle_deg"]
    assert math.degrees(optics.brewster_angle(eta1, eta2)) == table["brewster_angle_deg"]


def reference_fresnel(c, eta1, eta2, model):
    """The Rust `Interface` methods transcribed operation for operation in numpy (of c's dtype).

    A bindings check only: it shows that the binding calls the Rust code at the argument's precision
    (same bits), not that the physics is right; `test_reflection_and_energy` checks the physics against
    formulations written independently of the code."""
    t = c.dtype.type
    one, half = t(1), t(0.5)
    c = np.fmin(np.fmax(t(0), c), one)  # clamp_to: NaN-ignoring max, min (NaN → 0)
    eta = t(eta1) / t(eta2)
    sin2 = eta * eta * (one - c * c)
    matched = t(eta1) == t(eta2)
    tir = (sin2 >= one) & (not matched)
    with np.errstate(invalid="ignore"):
        cos_t = np.where(matched, c, np.where(tir, t(0), np.sqrt(one - sin2)))
    r0 = ((t(eta1) - t(eta2)) / (t(eta1) + t(eta2))) ** 2

    def q2(a, b):
        with np.errstate(invalid="ignore", divide="ignore"):
            q = (a - b) / (a + b)
        return q * q

    def pow5(x):
        x = one - x
        x2 = x * x
        return x2 * x2 * x

    rs = np.where(tir, one, t(0) if eta == one else q2(eta * c, cos_t))
    rp = np.where(tir, one, t(0) if eta == one else q2(c, eta * cos_t))
    if model == "s":
        return rs
    if model == "p":
        return rp
    if model == "exact":
        return np.where(tir, one, half * (rs + rp))
    if model == "schlick":
        return r0 + (one - r0) * pow5(c)
    if eta1 <= eta2:
        return r0 + (one - r0) * pow5(c)
    return np.where(tir, one, r0 + (one - r0) * pow5(cos_t))


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("model", optics.MODELS)
@pytest.mark.parametrize("eta1,eta2", PAIRS)
def test_fresnel_is_the_rust_expression_at_each_precision(dtype, model, eta1, eta2):
    rng = np.random.default_rng(1)
    c = np.concatenate([rng.random(2000), [0.0, 1.0, 0.5, -0.1, 1.1, np.nan]]).astype(dtype)
    got = optics.fresnel(c, dtype(eta1), dtype(eta2), model=model)
    assert got.dtype == dtype
    assert_bits(got, reference_fresnel(c, eta1, eta2, model).astype(dtype))


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_refract_and_reflect_are_the_rust_expressions(dtype):
    rng = np.random.default_rng(2)
    t = dtype
    i = rng.normal(size=(3000, 3)).astype(t)
    i /= np.linalg.norm(i, axis=-1, keepdims=True)
    n = np.array([0, 1, 0], dtype=t)
    i[:, 1] = -np.abs(i[:, 1])
    eta1, eta2 = t(1.5), t(1.0)
    # glam's dot: (x·x' + y·y') + z·z'; the Rust expressions in the same order.
    dot = (i[:, 0] * n[0] + i[:, 1] * n[1]) + i[:, 2] * n[2]
    r = i - n * (t(2) * dot)[:, None]
    assert_bits(optics.reflect(i, n), r)
    c = np.fmin(np.fmax(t(0), -dot), t(1))
    eta = eta1 / eta2
    sin2 = eta * eta * (t(1) - c * c)
    tir = sin2 >= t(1)
    with np.errstate(invalid="ignore"):
        cos_t = np.where(tir, t(0), np.sqrt(t(1) - sin2))
    expected = i * eta + n * (eta * c - cos_t)[:, None]
    expected[tir] = 0
    got, got_tir = optics.refract(i, n, eta1, eta2)
    np.testing.assert_array_equal(got_tir, tir)
    assert tir.any() and not tir.all()
    assert_bits(got, expected)


def test_large_arrays_split_across_threads_give_the_same_bits():
    rng = np.random.default_rng(3)
    c = rng.random(200_003)
    e2 = 1.0 + rng.random(200_003)
    whole = optics.fresnel(c, 1.2, e2)
    pieces = np.concatenate([optics.fresnel(c[k : k + 1000], 1.2, e2[k : k + 1000]) for k in range(0, c.size, 1000)])
    assert_bits(whole, pieces)
    i = rng.normal(size=(100_001, 3))
    t_whole, tir_whole = optics.refract(i, [0.0, 0.0, 1.0], 1.3, e2[:100_001])
    t_small, tir_small = optics.refract(i[:500], [0.0, 0.0, 1.0], 1.3, e2[:500])
    assert_bits(t_whole[:500], t_small)
    np.testing.assert_array_equal(tir_whole[:500], tir_small)


# ----------------------------------------------------------------------------------------------
# Broadcasting and dtypes.


def test_broadcast_shapes():
    c = np.linspace(0, 1, 5)[:, None]
    eta2 = np.array([1.1, 1.3, 1.5, 2.0])[None, :]
    r = optics.fresnel(c, 1.0, eta2)
    assert r.shape == (5, 4)
    for k in range(4):
        np.testing.assert_array_equal(r[:, k], optics.fresnel(c[:, 0], 1.0, eta2[0, k]))
    i = np.random.default_rng(4).normal(size=(2, 1, 3))
    n = np.eye(3)[None, [0, 1, 2, 1]]  # (1, 4, 3)
    assert optics.reflect(i, n).shape == (2, 4, 3)
    t, tir = optics.refract(i, n, np.array([1.0, 1.5])[:, None], 1.2)
    assert t.shape == (2, 4, 3) and tir.shape == (2, 4) and tir.dtype == np.bool_
    assert optics.critical_angle(np.array([[1.5], [2.0]]), [1.0, 1.2, 3.0]).shape == (2, 3)
    assert optics.conductor_fresnel(np.ones((3, 1)), [0.2, 0.3], 3.0).shape == (3, 2)
    assert optics.reflect([0.0, -1.0, 0.0], [0.0, 1.0, 0.0]).shape == (3,)


def test_scalars_give_numpy_scalars():
    r = optics.fresnel(1.0, 1.0, 1.5)
    assert isinstance(r, np.float64) and np.isclose(r, 0.04)
    t, tir = optics.refract([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], 1.0, 1.5)
    assert t.shape == (3,) and isinstance(tir, np.bool_) and not tir


@pytest.mark.parametrize(
    "args,dtype",
    [
        ((np.float32(0.5), np.float32(1.0), np.float32(1.5)), np.float32),
        ((np.array([0.5], np.float32), 1.0, 1.5), np.float32),  # Python floats are weak (NEP 50)
        ((np.array([0.5]), 1.0, 1.5), np.float64),
        ((np.array([0.5], np.float32), np.array([1.0]), 1.5), np.float64),  # f32 with f64: f64
        ((1, 1, 2), np.float64),  # ints: float64
        (([0.5, 1], [1, 1], 2), np.float64),
        ((np.array([0.5], np.float16), 1.0, 1.5), np.float32),
    ],
)
def test_dtypes_follow_numpy_promotion(args, dtype):
    assert np.asarray(optics.fresnel(*args)).dtype == dtype
    assert np.asarray(optics.transmittance(*args)).dtype == dtype


def test_vector_dtypes():
    i32 = np.array([[0.6, -0.8, 0.0]], np.float32)
    assert optics.reflect(i32, i32 * 0 + [0, 1, 0]).dtype == np.float64  # the list is float64
    n32 = np.array([0, 1, 0], np.float32)
    assert optics.reflect(i32, n32).dtype == np.float32
    t, _ = optics.refract(i32, n32, 1.0, 1.5)
    assert t.dtype == np.float32
    assert optics.critical_angle(np.float32(1.5), np.float32(1.0)).dtype == np.float32


# ----------------------------------------------------------------------------------------------
# Physics.


def unit_directions(count, seed=5):
    rng = np.random.default_rng(seed)
    i = rng.normal(size=(count, 3))
    i[:, 2] = -np.abs(i[:, 2])  # towards a surface with normal +z
    return i / np.linalg.norm(i, axis=-1, keepdims=True)


@pytest.mark.parametrize("eta1,eta2", PAIRS)
def test_refraction_obeys_snells_law_and_the_tir_condition(eta1, eta2):
    i = unit_directions(5000)
    n = np.array([0.0, 0.0, 1.0])
    t, tir = optics.refract(i, n, eta1, eta2)
    sin_i = np.linalg.norm(np.cross(i, n), axis=-1)
    np.testing.assert_array_equal(tir, (eta1 / eta2) ** 2 * (1 - i[:, 2] ** 2) >= 1)
    assert np.all(t[tir] == 0)
    ok = ~tir
    np.testing.assert_allclose(np.linalg.norm(t[ok], axis=-1), 1.0, atol=1e-14)  # |t| = 1 (22)
    sin_t = np.linalg.norm(np.cross(t[ok], n), axis=-1)
    np.testing.assert_allclose(eta1 * sin_i[ok], eta2 * sin_t, atol=1e-13)  # Snell's law (15)
    assert np.all(t[ok] @ n <= 0)  # transmitted into the far side
    # t lies in the plane of incidence.
    np.testing.assert_allclose(np.einsum("ij,ij->i", np.cross(i[ok], n), t[ok]), 0.0, atol=1e-14)
    # Where TIR, every reflectance is 1 and transmittance 0 (except plain Schlick, which ignores TIR).
    cos_i = -i[:, 2]
    for model in ("exact", "s", "p", "schlick2"):
        assert np.all(optics.fresnel(cos_i[tir], eta1, eta2, model=model) == 1)
    assert np.all(optics.transmittance(cos_i[tir], eta1, eta2) == 0)


@pytest.mark.parametrize("eta1,eta2", PAIRS)
def test_reflection_and_energy(eta1, eta2):
    i = unit_directions(3000, seed=6)
    n = np.array([0.0, 0.0, 1.0])
    r = optics.reflect(i, n)
    np.testing.assert_allclose(np.linalg.norm(r, axis=-1), 1.0, atol=1e-15)  # (14)
    np.testing.assert_allclose(r @ n, -(i @ n), atol=1e-15)
    cos_i = np.linspace(0, 1, 1001)
    for model in optics.MODELS:
        R = optics.fresnel(cos_i, eta1, eta2, model=model)
        assert np.all((R >= 0) & (R <= 1))
    # Independently of (27a, 27b): Fresnel's sine and tangent laws with θt from Snell's law (15) ...
    theta_i = np.arccos(cos_i[1:-1])
    sin_t = eta1 / eta2 * np.sin(theta_i)
    ok = sin_t < 1
    theta_t = np.arcsin(sin_t[ok])
    ti = theta_i[ok]
    with np.errstate(invalid="ignore", divide="ignore"):
        rs = np.where(ti == theta_t, 0.0, (np.sin(ti - theta_t) / np.sin(ti + theta_t)) ** 2)
        rp = np.where(ti == theta_t, 0.0, (np.tan(ti - theta_t) / np.tan(ti + theta_t)) ** 2)
    c = cos_i[1:-1][ok]
    np.testing.assert_allclose(optics.fresnel(c, eta1, eta2, "s"), rs, atol=1e-12)
    np.testing.assert_allclose(optics.fresnel(c, eta1, eta2, "p"), rp, atol=1e-12)
    np.testing.assert_allclose(optics.fresnel(c, eta1, eta2), 0.5 * (rs + rp), atol=1e-12)
    # ... and the transmitted power from the amplitude transmission coefficients (energy, not 1 − R).
    ct = np.cos(theta_t)
    ts = 2 * eta1 * c / (eta1 * c + eta2 * ct)
    tp = 2 * eta1 * c / (eta2 * c + eta1 * ct)
    T = 0.5 * (eta2 * ct) / (eta1 * c) * (ts**2 + tp**2)
    np.testing.assert_allclose(optics.transmittance(c, eta1, eta2), T, atol=1e-12)
    np.testing.assert_allclose(optics.fresnel(1.0, eta1, eta2), ((eta1 - eta2) / (eta1 + eta2)) ** 2, rtol=1e-12)  # R0 (31)


def test_special_angles():
    np.testing.assert_allclose(optics.critical_angle(1.5, 1.0), math.asin(1 / 1.5))
    assert np.isnan(optics.critical_angle(1.0, 1.5)) and np.isnan(optics.critical_angle(1.2, 1.2))
    tc = optics.critical_angle(1.33, 1.0)
    below, above = math.cos(tc * (1 - 1e-9)), math.cos(tc * (1 + 1e-9))
    assert optics.fresnel(below, 1.33, 1.0) < 1 and optics.fresnel(above, 1.33, 1.0) == 1
    for eta1, eta2 in [(1.0, 1.5), (1.33, 1.0), (1.0, 5.0)]:
        tb = optics.brewster_angle(eta1, eta2)
        np.testing.assert_allclose(tb, math.atan(eta2 / eta1))
        assert optics.fresnel(math.cos(tb), eta1, eta2, model="p") < 1e-28  # R∥ vanishes at θB


def test_conductor_fresnel():
    c = np.linspace(0, 1, 101)
    # A conductor with k = 0 is a dielectric.
    np.testing.assert_allclose(optics.conductor_fresnel(c, 1.5, 0.0), optics.fresnel(c, 1.0, 1.5), atol=1e-15)
    eta, k = 0.2, 3.0
    r = optics.conductor_fresnel(c, eta, k)
    np.testing.assert_allclose(r[-1], ((eta - 1) ** 2 + k**2) / ((eta + 1) ** 2 + k**2), rtol=1e-12)
    np.testing.assert_allclose(r[0], 1.0)
    assert np.all((r >= 0) & (r <= 1))
    r_water = optics.conductor_fresnel(1.0, eta, k, eta_outside=1.33)
    np.testing.assert_allclose(r_water, ((eta - 1.33) ** 2 + k**2) / ((eta + 1.33) ** 2 + k**2), rtol=1e-12)


# ----------------------------------------------------------------------------------------------
# Errors.


def test_errors_are_clear():
    with pytest.raises(ValueError, match="unknown Fresnel model 'shlick'"):
        optics.fresnel(0.5, 1.0, 1.5, model="shlick")
    with pytest.raises(ValueError, match="eta2 must be finite and > 0"):
        optics.fresnel([0.5, 0.6], 1.0, [1.5, -1.0])
    with pytest.raises(ValueError, match="eta1 must be finite"):
        optics.refract([0, 0, -1.0], [0, 0, 1.0], np.nan, 1.0)
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        optics.reflect([1.0, 0.0], [0.0, 1.0])
    with pytest.raises(ValueError):
        optics.fresnel(np.ones(3), 1.0, np.ones(4) * 1.5)  # shapes do not broadcast
    with pytest.raises(TypeError):
        optics.fresnel(np.array([0.5 + 1j]), 1.0, 1.5)


def test_versions_agree_with_cargo_toml():
    import re

    import snell

    cargo = (ROOT / "Cargo.toml").read_text()
    version = re.search(r'\[workspace\.package\][^\[]*?\bversion = "([^"]+)"', cargo, re.S).group(1)
    assert snell.__version__ == version
    out = subprocess.run([str(snell_cli()), "--version"], check=True, capture_output=True, text=True).stdout
    assert out.strip() == f"snell {version}"
