"""``mbs.CreateHypoidGearMesh`` arguments: a preset name for ``design=``, and bad
arguments refused with one line that names the argument as the caller wrote it."""

import numpy as np
import pytest

pytestmark = pytest.mark.exudyn
import exudyn as exu  # noqa: E402

import hypoid_exu.mbs  # noqa: E402, F401  (binds mbs.CreateHypoidGearMesh)
from hypoid_exu.design import load_preset  # noqa: E402
from hypoid_exu.errors import DesignError  # noqa: E402
from hypoid_exu.mbs.frames import GLOBAL_FROM_SF, body_rotation_matrix  # noqa: E402
from hypoid_exu.mesh import mesh_vectors, resolve_mesh_point  # noqa: E402


def _bodies(design):
    """A pinion and a gear on Rxyz nodes at the design's centroids, nothing else."""
    from exudyn.utilities import RigidBodyInertia

    mv = mesh_vectors(design, resolve_mesh_point(design))
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    bodies = [mbs.CreateRigidBody(inertia=RigidBodyInertia(10.0, np.diag([0.03, 0.03, 0.05])),
                                  referencePosition=GLOBAL_FROM_SF @ c,
                                  referenceRotationMatrix=body_rotation_matrix(frame),
                                  nodeType=exu.NodeType.RotationRxyz)
              for frame, c in ((mv.pinion_frame, mv.pinion_centroid_f),
                               (mv.gear_frame, mv.gear_centroid_f))]
    return sc, mbs, bodies


@pytest.fixture(scope="module")
def base():
    return load_preset("cheng-lim-2001")


def test_design_by_preset_name_is_the_loaded_preset(base):
    """design="cheng-lim-2001" builds the same mesh as design=load_preset(...): the same
    fixed mesh vector b (exactly) and the same stiffness K_m = 6.0e8 N/m of the preset."""
    vectors = []
    for design in ("cheng-lim-2001", base):
        sc, mbs, bodies = _bodies(base)
        h = mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design, kinematics="fixed",
                                     sensor=False, returnDict=True)
        assert h.kernel.law.stiffness == pytest.approx(base.mesh.stiffness, rel=0)
        vectors.append(h.mesh_vector)
    np.testing.assert_array_equal(vectors[0], vectors[1])
    assert base.mesh.stiffness == pytest.approx(6.0e8, rel=1e-12)


def test_design_by_file(base, tmp_path):
    """design= a design file (str ending in .toml, or a Path): the same b as the preset it
    copies, to 1e-12 (the file holds the values in mm and N/m: a round trip)."""
    from hypoid_exu.design import preset_text

    path = tmp_path / "mine.toml"
    path.write_text(preset_text("cheng-lim-2001"))
    vectors = []
    for design in (base, str(path), path):
        sc, mbs, bodies = _bodies(base)
        vectors.append(mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=design,
                                                kinematics="fixed", sensor=False,
                                                returnDict=True).mesh_vector)
    for b in vectors[1:]:
        np.testing.assert_allclose(b, vectors[0], rtol=0, atol=1e-12 * np.abs(b).max())


@pytest.mark.parametrize("kwargs, message", [
    ({"bodyNumbers": "P"}, "bodyNumbers='P', expected [pinion, gear], two rigid-body"),
    ({"nodeNumbers": [0]}, "nodeNumbers=[0], expected [pinion, gear], two RotationRxyz"
                           " node indices"),
    ({"nodeNumbers": [0, "gear"]}, "nodeNumbers=[0, 'gear']: the gear 'gear' is not an"
                                   " index"),
    ({"form": "symbolic"}, "CreateHypoidGearMesh: form='symbolic' exists"
                                   " for the paper's linear fixed mesh only"),
    ({"form": "cpp"}, "form='cpp', expected one of symbolic, python, auto"),
    ({"userFunction": "python"}, "userFunction='python' is now form='python'"),
    ({"design": "cheng-lim-2002"}, "design='cheng-lim-2002' is not a shipped preset"
                                   " (expected one of: cheng-lim-2001,"),
    ({"design": 2001}, "design=2001 (int), expected a GearSetDesign"),
    ({"backlash": "50um"}, "backlash='50um', expected a finite number >= 0 [m]"),
    ({"backlash": float("nan")}, "backlash=nan, expected a finite number >= 0 [m]"),
    ({"meshTable": "table.csv", "design": None}, "meshTable='table.csv', expected a"
                                                 " hypoid_exu.mesh.MeshTable"),
    ({"excitation": 1e-6, "kinematics": "fixed"}, "excitation=1e-06, expected a TE in"
                                                  " time"),
    ({"globalFromSf": np.eye(2)}, "globalFromSf=[[1.0, 0.0], [0.0, 1.0]], expected a 3x3"
                                  " rotation"),
    ({"globalFromSf": 2 * np.eye(3)}, "expected a 3x3 rotation matrix (orthonormal,"
                                      " determinant +1)"),
    ({"originSf": [0.0, 0.0]}, "originSf=[0.0, 0.0], expected 3 finite numbers [m]"),
])
def test_bad_arguments_one_line_naming_the_argument(base, kwargs, message):
    sc, mbs, bodies = _bodies(base)
    args = {"design": base, **kwargs}
    if "nodeNumbers" not in args:
        args.setdefault("bodyNumbers", bodies)
    with pytest.raises(DesignError) as info:
        mbs.CreateHypoidGearMesh(**args)
    text = str(info.value)
    assert message in text and "\n" not in text
    assert text.startswith("CreateHypoidGearMesh: ")


def test_symbolic_on_the_fixed_contact_mesh_names_user_function(base):
    """The refusal found only once the kernel is built (a one-sided law on the fixed
    mesh) names form= as well."""
    import dataclasses

    contact = dataclasses.replace(base, mesh=dataclasses.replace(base.mesh, law="contact"))
    sc, mbs, bodies = _bodies(base)
    with pytest.raises(DesignError, match=r"form='symbolic' exists .* use"
                                          r" form='python' or 'auto'") as info:
        mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design=contact, kinematics="fixed",
                                 form="symbolic")
    assert "kind=" not in str(info.value)


def test_a_contact_law_given_with_a_linear_design_gets_the_tooth_pair_paths():
    """design="cheng-lim-2001-tca" (whose [mesh] law is linear) with law=ContactLaw(...):
    the mesh follows the TCA's tooth-pair paths (several pairs, flank edges), as with
    [mesh] law = "contact" — not the linear law's one periodic effective mesh."""
    from hypoid_exu.mesh.force_law import ContactLaw

    tca = load_preset("cheng-lim-2001-tca")
    assert tca.mesh.law == "linear"
    sc, mbs, bodies = _bodies(tca)
    h = mbs.CreateHypoidGearMesh(bodyNumbers=bodies, design="cheng-lim-2001-tca",
                                 law=ContactLaw(pair_stiffness=5.3e8, pair_damping=2.4e3),
                                 sensor=False, returnDict=True)
    table = h.kernel.table
    assert table.source == "tca" and not table.drive.periodic
    assert len({pair for flank, pair in h.kernel.rows if flank == "drive"}) >= 2


def test_auto_connector_says_why_it_is_not_symbolic(base):
    """"auto" builds the symbolic form where it can; where it cannot (a TE sampled on the
    step grid, the contact law) the handles say why, for the run's note."""
    import dataclasses

    from hypoid_exu.mbs.model import build_model
    from hypoid_exu.mesh.excitation import HarmonicTE, multisine_te, sampled_on_grid

    harmonic = HarmonicTE(frequencies_hz=(800.0,), amplitudes_m=(1e-6,))
    model = build_model(base, excitation=harmonic, form="auto")
    assert (model.form, model.handles.mesh.form_reason) == ("symbolic", "")
    table = sampled_on_grid(multisine_te(200.0, 400.0, resolution_hz=10.0, rms_m=1e-6),
                            time_step=1e-4, period=0.1)
    model = build_model(base, excitation=table, form="auto")
    assert model.form == "python"
    assert model.handles.mesh.form_reason == ("the TE is a table sampled on the time-step grid,"
                                              " which has no symbolic form")
    model = build_model(base, excitation=table, form="python")  # asked for: no reason
    assert model.handles.mesh.form_reason == ""
    contact = dataclasses.replace(base, mesh=dataclasses.replace(base.mesh, law="contact"))
    model = build_model(contact, excitation=harmonic, form="auto")
    assert model.form == "python"
    assert model.handles.mesh.form_reason.startswith("the mesh reads all 12 node coordinates")
