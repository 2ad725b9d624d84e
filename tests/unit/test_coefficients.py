"""Cd/Cl, windows, dominant frequency and Strouhal number, probe files."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pysphys.errors import CaseError
from pysphys.post.coefficients import (dominant_frequency, force_coefficients, format_summary, parse_axis,
                                       parse_window, read_probe_csv, resolve_window, strouhal, summarize)


def test_force_coefficients_definition():
    # 2-D cylinder D = 0.2 m, U = 1 m/s, rho = 1000: q·D = 0.5·1000·1·0.2 = 100 N/m
    f = np.array([[205.0, 0.0, -35.0], [190.0, 0.0, 70.0]])
    cd, cl = force_coefficients(f, uref=1.0, lref=0.2, rhoref=1000.0)
    np.testing.assert_allclose(cd, [2.05, 1.90])
    np.testing.assert_allclose(cl, [-0.35, 0.70])
    cd3, cl3 = force_coefficients(f, 1.0, 0.2, 1000.0, span=0.5, liftaxis="-z")
    np.testing.assert_allclose(cd3, [4.1, 3.8])
    np.testing.assert_allclose(cl3, [0.7, -1.4])
    _, cly = force_coefficients(np.array([[0.0, 50.0, 0.0]]), 2.0, 0.1, 1000.0, liftaxis="y")
    assert cly[0] == pytest.approx(50.0 / (0.5 * 1000 * 4 * 0.1))
    with pytest.raises(CaseError):
        force_coefficients(f, 0.0, 0.2, 1000.0)
    with pytest.raises(CaseError):
        parse_axis("w")


def test_windows():
    assert parse_window(None) == (None, None)
    assert parse_window("5:10") == (5.0, 10.0)
    assert parse_window("5:") == (5.0, None)
    assert parse_window(":4.5") == (None, 4.5)
    for bad in ("5", "a:b", "6:5"):
        with pytest.raises(CaseError):
            parse_window(bad)
    t = np.linspace(0.0, 10.0, 501)
    assert resolve_window(t) == (5.0, 10.0)                # default: the last half
    assert resolve_window(t, (None, 8.0)) == (4.0, 8.0)
    assert resolve_window(t, (2.0, None)) == (2.0, 10.0)


@pytest.mark.parametrize("f0", [0.83, 2.37, 4.9])
def test_dominant_frequency_of_noisy_trending_sinusoid(f0):
    rng = np.random.default_rng(int(f0 * 100))
    t = np.arange(0.0, 6.0, 0.02)                           # 50 Hz sampling, 6 s: resolution 0.167 Hz
    y = 0.7 * np.sin(2 * np.pi * f0 * t + 0.4) + 0.3 * t + 1.5 + rng.normal(0, 0.1, t.size)
    fr = dominant_frequency(t, y)
    assert fr.frequency == pytest.approx(f0, rel=0.01)      # parabolic interpolation beats 1/T by far
    assert fr.amplitude == pytest.approx(0.7, rel=0.1)
    assert fr.resolution == pytest.approx(1 / 6.0, rel=0.01)
    assert "parabolic" in fr.method


def test_dominant_frequency_uneven_sampling_and_window():
    rng = np.random.default_rng(2)
    t = np.sort(rng.uniform(0.0, 10.0, 700))
    y = np.where(t < 4.0, np.sin(2 * np.pi * 3.0 * t), np.sin(2 * np.pi * 1.2 * t))
    y[::50] = np.nan                                        # probe dummies are skipped
    fr = dominant_frequency(t, y, (4.0, 10.0))
    assert fr.frequency == pytest.approx(1.2, rel=0.01)
    assert "resampled" in fr.method


def test_no_frequency_for_steady_or_short_signal():
    t = np.linspace(0, 5, 200)
    fr = dominant_frequency(t, 2.0 + 0.01 * t)               # a pure trend: nothing after detrending
    assert math.isnan(fr.frequency) or fr.amplitude < 1e-6
    assert math.isnan(dominant_frequency(t[:5], t[:5]).frequency)


def test_summarize_cylinder_like_signal():
    t = np.arange(0.0, 20.0, 0.02)
    fl = 0.975                                              # St = f D / U = 0.195 with D = 0.2, U = 1
    cl = 0.7 * np.sin(2 * np.pi * fl * t)
    cd = 1.35 + 0.05 * np.sin(4 * np.pi * fl * t) + np.where(t < 5, 1.0, 0.0)   # start-up transient
    s = summarize(t, cd, cl, lref=0.2, uref=1.0)
    assert s["window"] == [pytest.approx(9.99), pytest.approx(19.98)]   # last half of [0, 19.98]
    assert s["cd_mean"] == pytest.approx(1.35, abs=0.005)
    assert s["cl_amplitude"] == pytest.approx(0.7, rel=0.01)
    assert s["cl_rms"] == pytest.approx(0.7 / math.sqrt(2), rel=0.02)
    assert s["strouhal"] == pytest.approx(0.195, rel=0.01)
    assert s["frequency_source"] == "Cl"
    text = format_summary(s)
    assert "Strouhal" in text and "last half" in text
    # a probe signal overrides Cl for the frequency
    s2 = summarize(t, cd, cl + np.random.default_rng(0).normal(0, 2.0, t.size), lref=0.2, uref=1.0,
                   window=(8.0, None), probe=(t, np.cos(2 * np.pi * fl * t)), probe_name="Vel.z")
    assert s2["frequency_source"] == "Vel.z"
    assert s2["strouhal"] == pytest.approx(0.195, rel=0.01)
    assert s2["window"][0] == 8.0 and s2["window_rule"] == "given"
    with pytest.raises(CaseError):
        summarize(t, cd, cl, lref=0.2, uref=1.0, window=(30.0, 40.0))
    assert strouhal(2.0, 0.1, 1.0) == pytest.approx(0.2)


def test_read_probe_csv(tmp_path):
    p = tmp_path / "Probe_Vel.csv"
    t = np.arange(0, 2, 0.05)
    rows = ["PosX [m]:;;1.0;1.5", "PosZ [m]:;;0.1;0.1", "Part;Time [s];Vel.z_0 [m/s];Vel.z_1 [m/s]"]
    rows += [f"{i};{ti:.3f};{np.sin(ti):.6f};{np.cos(ti):.6f}" for i, ti in enumerate(t)]
    p.write_text("\n".join(rows) + "\n")
    tt, v, name = read_probe_csv(str(p))
    np.testing.assert_allclose(tt, np.round(t, 3))
    np.testing.assert_allclose(v, np.sin(tt), atol=1e-6)
    assert name == "Vel.z_0 [m/s]"
    _, v1, n1 = read_probe_csv(str(p), 1)
    np.testing.assert_allclose(v1, np.cos(tt), atol=1e-6)
    _, _, n2 = read_probe_csv(str(p), "vel.z_1 [m/s]")
    assert n2 == n1
    with pytest.raises(CaseError, match="not found"):
        read_probe_csv(str(p), "Press")
    with pytest.raises(CaseError):
        read_probe_csv(str(p), 5)
    q = tmp_path / "bad.csv"
    q.write_text("a,b\n1,2\n")
    with pytest.raises(CaseError):
        read_probe_csv(str(q))


def test_blockage_correction_cylinder_in_channel():
    from pysphys.post.coefficients import blockage, confined_cd, unconfined_cd
    b = blockage(0.2, 2.0, 2.0)                 # D/H = 10 %: the FlowCylinder example
    assert b.ratio == pytest.approx(0.1)
    assert b.eps_solid == pytest.approx(math.pi ** 2 / 3 * 0.05 ** 2)     # 0.00822
    assert b.eps_wake == pytest.approx(0.05)
    assert b.factor == pytest.approx((1 + 0.0082247 + 0.05) ** 2, rel=1e-6)
    assert confined_cd(2.0, 0.2, 2.0) == pytest.approx(2.2397, abs=1e-3)
    assert unconfined_cd(confined_cd(2.03, 0.2, 2.0), 0.2, 2.0) == pytest.approx(2.03, rel=1e-10)
    # wider channels correct less; the correction vanishes as H grows
    assert confined_cd(2.0, 0.2, 20.0) < confined_cd(2.0, 0.2, 4.0) < confined_cd(2.0, 0.2, 2.0)
    assert confined_cd(2.0, 0.2, 2000.0) == pytest.approx(2.0, rel=1e-3)
    with pytest.raises(CaseError):
        blockage(0.2, 0.1, 2.0)
    t = np.linspace(0, 4, 201)
    s = summarize(t, np.full(t.size, 2.24), np.zeros(t.size), lref=0.2, uref=1.0, channel=2.0)
    assert s["blockage"] == pytest.approx(0.1)
    assert s["cd_mean_unconfined"] == pytest.approx(2.0, rel=0.005)
    assert "Blockage" in format_summary(s)


def test_unconfined_strouhal_uses_the_drag_correction_velocity():
    """St is corrected with the velocity factor 1 + ε whose square corrects the drag: at 10 % blockage and
    C_D 1.35, ε = π²/3 · 0.05² + 0.025 · 1.35 = 0.0420."""
    from pysphys.post.coefficients import blockage, unconfined_strouhal
    b = blockage(0.2, 2.0, 1.35)
    assert b.eps_solid + b.eps_wake == pytest.approx(math.pi ** 2 / 3 * 0.0025 + 0.025 * 1.35, rel=1e-12)
    st = unconfined_strouhal(0.1776, 1.35, 0.2, 2.0)
    assert st == pytest.approx(0.1776 / 1.0420, rel=1e-3)
    assert (0.1776 / st) ** 2 == pytest.approx(b.factor, rel=1e-12)
