"""CRASH3 crush energy (crashrecon.crush) against the closed forms it must reproduce."""

from __future__ import annotations

import math

import pytest

from crashrecon.crush import Stiffness, crush_energy, stiffness_from_barrier


def test_uniform_full_width_crush_gives_the_barrier_equivalent_speed():
    """With A, B from V = b0 + b1·C, a uniform crush C over the face width dissipates the
    kinetic energy of a barrier impact at V: E = m (b0 + b1 C)² / 2."""
    m, w, b0, b1 = 1500.0, 1.6, 2.2, 30.0
    k = stiffness_from_barrier(m, w, b0, b1)
    for c in (0.05, 0.2, 0.45):
        energy = crush_energy([c] * 6, w, k)
        assert energy == pytest.approx(0.5 * m * (b0 + b1 * c) ** 2, rel=1e-12)


def test_piecewise_linear_profile_equals_the_integral_of_the_force():
    """The six-point formula is the exact integral of A·C + B·C²/2 + G over the damage width
    for a crush linear between the points (checked by a fine midpoint sum)."""
    k = Stiffness(62_400.0, 230_000.0)
    crush = [0.10, 0.14, 0.18, 0.26, 0.31, 0.38]
    width = 1.17
    n = 20_000
    total = 0.0
    for i in range(n):
        s = (i + 0.5) / n * 5.0  # position in segments
        j = min(int(s), 4)
        c = crush[j] + (crush[j + 1] - crush[j]) * (s - j)
        total += (k.a_n_per_m * c + k.b_n_per_m2 * c * c / 2 + k.g_n) * width / n
    assert crush_energy(crush, width, k) == pytest.approx(total, rel=1e-7)


def test_pdof_correction_and_bad_input():
    k = Stiffness(50_000.0, 300_000.0)
    e0 = crush_energy([0.2] * 6, 1.5, k)
    assert crush_energy([0.2] * 6, 1.5, k, pdof=math.radians(30)) == pytest.approx(e0 * (1 + math.tan(math.radians(30)) ** 2))
    assert crush_energy([0.0] * 6, 1.5, k) == pytest.approx(1.5 * k.g_n)  # only the no-crush threshold
    with pytest.raises(ValueError, match="6 points"):
        crush_energy([0.1] * 5, 1.5, k)
    with pytest.raises(ValueError, match="≥ 0"):
        crush_energy([0.1, -0.1, 0, 0, 0, 0], 1.5, k)
    with pytest.raises(ValueError, match="45°"):
        crush_energy([0.1] * 6, 1.5, k, pdof=math.radians(60))
    with pytest.raises(ValueError, match="B"):
        Stiffness(1.0, 0.0)
