"""The plate model of the tooth compliance (hypoid_exu.ltca.tooth_plate, docs/ltca.md)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from hypoid_exu.design import load_preset
from hypoid_exu.design.spec import GeometryDesign
from hypoid_exu.errors import DesignError
from hypoid_exu.ltca.tooth import STEEL_POISSON_RATIO, STEEL_YOUNG_MODULUS
from hypoid_exu.ltca.tooth_models import tooth_compliance
from hypoid_exu.ltca.tooth_plate import PlateToothCompliance, section_compliance
from hypoid_exu.ltca.tooth_points import flank_grid
from hypoid_exu.tca import run_tca
from hypoid_exu.units import MM

#: N/(mm·µm) in N/m²
N_PER_MM_UM = 1e9


@pytest.fixture(scope="module")
def design():
    return load_preset("cheng-lim-2001-tca")


@pytest.fixture(scope="module")
def plates(design) -> dict[str, PlateToothCompliance]:
    out = {}
    for member in ("pinion", "gear"):
        model = tooth_compliance(design, member, model="plate")
        assert isinstance(model, PlateToothCompliance)
        out[member] = model
    return out


@pytest.fixture(scope="module")
def grids(design):
    return {m: flank_grid(design, m, n_length=13, n_depth=5) for m in ("pinion", "gear")}


def _mean(design, member):
    c = run_tca(design).mean
    if member == "pinion":
        return c.point_pinion[None], c.normal_pinion[None]
    return c.point_gear[None], c.normal_gear[None]


# invalid input -----------------------------------------------------------------------

def test_invalid_arguments(design):
    with pytest.raises(DesignError, match="member='wheel'"):
        tooth_compliance(design, "wheel", model="plate")
    with pytest.raises(DesignError, match="model='beam'"):
        tooth_compliance(design, "gear", model="beam")
    with pytest.raises(DesignError, match="side='both'"):
        tooth_compliance(design, "gear", model="plate", side="both")
    # coast places the pinion by the coast TCA, which needs the convex-flank settings
    with pytest.raises(DesignError, match=r"\[pinion_machine_coast\]"):
        tooth_compliance(design, "pinion", model="plate", side="coast")
    with pytest.raises(DesignError, match=r"no \[gearset\]"):
        tooth_compliance(GeometryDesign(name="bare"), "gear", model="plate")


def test_invalid_points(plates):
    plate = plates["gear"]
    with pytest.raises(DesignError, match="shape"):
        plate.matrix(np.zeros((3, 2)), np.zeros((3, 2)))
    with pytest.raises(DesignError, match="unit vectors"):
        plate.matrix(np.zeros((2, 3)), np.ones((2, 3)))
    with pytest.raises(DesignError, match="not finite"):
        plate.matrix(np.full((1, 3), np.nan), np.array([[1.0, 0.0, 0.0]]))


def test_cached(design, plates):
    assert tooth_compliance(design, "gear", model="plate") is plates["gear"]


# reference values --------------------------------------------------------------------

def test_section_geometry_at_the_mean_point(design, plates):
    # the mean contact sits 9.34 mm above the gear root and 4.57 mm below the pinion root;
    # the two add up to the whole depth 12.51 mm plus the clearance 1.39 mm (blank data)
    eta = {}
    for member, plate in plates.items():
        a, eta[member], _, sin_alpha = plate.coordinates(*_mean(design, member))
        depth = float(plate.tooth.depth(a)[0])
        # the normal is 20.4° from the thickness direction: between the pinion (20°) and
        # gear (22.5°) blade angles, as the hypoid normal must be
        assert math.degrees(math.asin(abs(sin_alpha[0]))) == pytest.approx(20.4, abs=0.1)
    blank = plates["gear"].tooth.blank
    assert eta["gear"][0] + eta["pinion"][0] == pytest.approx(depth + blank.clearance, rel=1e-9)
    assert eta["gear"][0] / MM == pytest.approx(9.34, abs=0.01)
    # gear tooth 5.87 mm thick at the mean point (normal pitch 17.6 mm − slot 11.7 mm)
    a, e, _, _ = plates["gear"].coordinates(*_mean(design, "gear"))
    assert plates["gear"].tooth.thickness(a, e)[0] / MM == pytest.approx(5.87, abs=0.01)


def test_single_pair_stiffness_per_face_width(design, plates):
    # c' = 1 / (q_pinion + q_gear) per unit face width at the mean contact: 24.2
    # N/(mm·µm).  ISO 10300-1 (method B) takes c' ≈ 14 for a steel pair including the
    # contact flattening, which this model leaves out (the loaded contact adds it), so
    # the tooth-only value must lie above 14 and within a factor 2.5 of it.
    q = sum(float(p.line_compliance(*_mean(design, m))[0]) for m, p in plates.items())
    c_prime = 1.0 / q / N_PER_MM_UM
    assert 14.0 < c_prime < 35.0
    assert c_prime == pytest.approx(24.20, rel=1e-3)  # regression value of this model


def test_section_integrals_against_quadpack(plates):
    # the 16-point Gauss rule against QUADPACK on the same integrands (1e-9: both
    # integrate a smooth rational function to round-off)
    tooth = plates["pinion"].tooth
    a = np.array([tooth.blank.mean_cone_distance])
    yi, yj = 9.0 * MM, 5.0 * MM
    e_p = STEEL_YOUNG_MODULUS / (1 - STEEL_POISSON_RATIO**2)
    g = STEEL_YOUNG_MODULUS / (2 * (1 + STEEL_POISSON_RATIO))

    def s(x):
        return float(tooth.thickness(a, np.array([x]))[0])

    bend = quad(lambda x: 12 * (yi - x) * (yj - x) / (e_p * s(x) ** 3), 0, yj)[0]
    shear = quad(lambda x: 1.2 / (g * s(x)), 0, yj)[0]
    comp = quad(lambda x: 1.0 / (e_p * s(x)), 0, yj)[0]
    root = 16 * yi * yj / (math.pi * e_p * s(0.0) ** 2)
    across, along = section_compliance(tooth, a, np.array([yi]), np.array([yj]))
    assert across[0] == pytest.approx(bend + shear + root, rel=1e-9)
    assert along[0] == pytest.approx(comp, rel=1e-9)


def test_uniform_beam_limit(plates):
    # a pinion section loaded at its root-most point: nothing to bend (m -> 0)
    tooth = plates["pinion"].tooth
    a = np.array([tooth.blank.mean_cone_distance])
    across, along = section_compliance(tooth, a, np.array([5 * MM]), np.array([0.0]))
    assert across[0] == 0.0 and along[0] == 0.0


# properties --------------------------------------------------------------------------

@pytest.mark.parametrize("member", ["pinion", "gear"])
def test_symmetric_positive_definite(plates, grids, member):
    c = plates[member].matrix(*grids[member].flat())
    assert np.array_equal(c, c.T)  # reciprocity (Maxwell–Betti), exact by construction
    eig = np.linalg.eigvalsh(c)
    # positive definite: the kernel is a Schur product of positive definite kernels
    # when the section does not change between the points; the mean-section rule keeps
    # the smallest eigenvalue above 1e-6 of the largest on this 65-point grid
    assert eig[0] > 1e-6 * eig[-1]


@pytest.mark.parametrize("member", ["pinion", "gear"])
def test_decays_away_from_the_load(plates, grids, member):
    c = plates[member].matrix(*grids[member].flat()).reshape(13, 5, 13, 5)
    row = c[6, 2, :, 2]  # load at mid-face, mid-depth; read along the face at that depth
    assert np.all(np.diff(row[6:]) < 0) and np.all(np.diff(row[:7]) > 0)
    # two grid steps (8.7 mm along the tooth, 1.2 decay lengths) away: 66 % of the peak
    # by the kernel, (1 + x) e^-x at x = 1.16 (the sections differ by a few %)
    assert row[4] / row[6] == pytest.approx(0.68, abs=0.04)
    # near the face ends (26 mm, 3.5 decay lengths, 1.4 mm from the free end) under 30 %:
    # the kernel's 0.14 doubled by the end's mirror image
    assert row[0] < 0.3 * row[6] and row[-1] < 0.3 * row[6]


def test_gear_tip_more_compliant_than_root(plates, grids):
    c = plates["gear"].matrix(*grids["gear"].flat()).reshape(13, 5, 13, 5)
    diag = np.array([c[6, k, 6, k] for k in range(5)])  # gear root -> gear tip
    assert np.all(np.diff(diag) > 0)
    # the pinion's depth index runs from its tip to its root: compliance falls
    cp = plates["pinion"].matrix(*grids["pinion"].flat()).reshape(13, 5, 13, 5)
    assert np.all(np.diff([cp[6, k, 6, k] for k in range(5)]) < 0)


def test_line_load_recovers_the_section_beam(design, plates):
    # a uniform line load across the face: the images about the free ends make the
    # lateral kernel integrate to one, so the deflection per unit width equals the
    # section's beam compliance (0.5 %: trapezoidal sum on 401 points)
    grid = flank_grid(design, "gear", n_length=401, n_depth=1, margin=0.0)
    pts, nrm = grid.flat()
    plate = plates["gear"]
    c = plate.matrix(pts, nrm)
    dz = plate.tooth.length / 400
    weights = np.full(401, dz)
    weights[[0, -1]] *= 0.5
    deflection = c @ weights
    assert deflection[200] == pytest.approx(plate.line_compliance(pts[200:201],
                                                                  nrm[200:201])[0], rel=5e-3)


def test_free_end_deflects_more(design, plates):
    # a point load at the toe end against one at mid-face, each divided by its section's
    # line compliance q and kernel peak 1/(4λ): the end's mirror image doubles the peak
    # (1 %: the other images are e^-7.7 small)
    grid = flank_grid(design, "gear", n_length=3, n_depth=1, margin=0.0)
    pts, nrm = grid.flat()
    plate = plates["gear"]
    c = np.diag(plate.matrix(pts, nrm))
    q = plate.line_compliance(pts, nrm)
    a, _, _, _ = plate.coordinates(pts, nrm)
    peak = 1.0 / (4.0 * plate.spread_per_depth * plate.tooth.depth(a))
    ratio = c / (q * peak)
    assert ratio[0] / ratio[1] == pytest.approx(2.0, rel=1e-2)
    assert ratio[2] / ratio[1] == pytest.approx(2.0, rel=1e-2)
    # and the thin toe of the gear tooth makes its end 2.8 times as compliant
    assert c[0] / c[1] == pytest.approx(2.82, rel=1e-2)


def test_point_compliance_magnitude(design, plates):
    # point-load compliance at the mean contact: pinion 0.258, gear 1.131 µm/kN (the line
    # compliance over the kernel's 4λ = 30 mm effective width); regression values, 0.5 %
    um_per_kn = 1e-6 / 1e3
    for member, ref in (("pinion", 0.2576), ("gear", 1.1313)):
        c = plates[member].matrix(*_mean(design, member))[0, 0] / um_per_kn
        assert c == pytest.approx(ref, rel=5e-3)
