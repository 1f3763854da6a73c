"""``hypoid-exu tca``: mean contact point and normal from the machine settings (TCA), or the
pitch-cone mesh alone; TE plot (Fig. 2), contact path.  The rows of the paper's Table 2
are printed beside ours only for the shipped presets that reproduce the paper
(:func:`hypoid_exu.report.paper.has_paper_reference`): a design of one's own is not the
paper's gear set."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..design.validators import SPIRAL_ANGLE_RANGE_DEG
from ..errors import DesignError
from ..progress import report
from ..report.paper import TABLE2, has_paper_reference
from ..report.tables import write_text_atomic
from ..units import ARCSEC, DEG, MM, UM
from .common import (
    add_design_arguments,
    geometry_from_args,
    prepare_out_dir,
    print_json,
)
from .progress_bar import progress_bar

if TYPE_CHECKING:
    from ..design.spec import GeometryDesign
    from ..geometry.cone_geometry import PitchCone
    from ..studies.assembly_sensitivity import AssemblySensitivity
    from ..tca.analysis import TCAResult
    from ..tca.pattern import ContactPattern

__all__ = ["register", "run", "path_csv", "sensitivity_text"]

#: row labels of the printed Table 2 (report.paper.TABLE2)
_TABLE2_LABELS = {"pitch_cone": "paper pitch cone", "tca": "paper TCA"}


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("tca", help="tooth contact analysis: mean mesh point/normal, TE, path")
    add_design_arguments(p)
    p.add_argument("--method", choices=("tca", "pitch-cone"), default="tca",
                   help="tca (machine settings) or pitch-cone ([gearset] + gear cutter radius)")
    p.add_argument("--spiral-angle-deg", type=float, default=None, metavar="DEG",
                   help="override [gearset] pinion_mean_spiral_angle_deg (pitch cone), >"
                   f" {SPIRAL_ANGLE_RANGE_DEG[0]:g} and < {SPIRAL_ANGLE_RANGE_DEG[1]:g}")
    p.add_argument("--side", choices=("drive", "coast"), default=None,
                   help="flank pair (default: [mesh] side); the coast TCA needs settings"
                   " for the pinion convex flank")
    p.add_argument("--strict-blank", action="store_true",
                   help="fail if the contact leaves the tooth inside the working cycle")
    p.add_argument("--paint-um", type=float, default=None, metavar="UM",
                   help="paint (marking compound) layer of the unloaded contact pattern"
                   " [µm], > 0 (default 6.35 = 0.00025 in)")
    p.add_argument("--sensitivity", action="store_true",
                   help="V-H check: per 0.01 mm / 0.01 deg of each [assembly] error, the"
                   " pattern centroid and path direction, TE p-p, contact ratio, backlash,"
                   " mesh point and normal, and the critical modes' frequencies")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", metavar="DIR", help="write tca_te.png, tca_contact_path.png,"
                   " tca_pattern.png, tca_path.csv (with --sensitivity:"
                   " tca_sensitivity.json)")
    p.add_argument("--quiet", action="store_true", help="no progress bar (drawn on a terminal)")
    p.set_defaults(func=run)


def path_csv(result: TCAResult) -> str:
    """The working-cycle path of contact as CSV text (mm, deg, arcsec)."""
    head = ("pinion_roll_deg,x_mm,y_mm,z_mm,n_x,n_y,n_z,te_arcsec,gear_roll_deg,"
            "cone_distance_mm,height_mm,on_tooth")
    rows = [head]
    for roll, cp, te, ok in zip(result.path_roll, result.path, result.path_te,
                                result.path_on_tooth, strict=True):
        p, n = cp.point / MM, cp.normal
        a = cp.blank.cone_distance / MM if cp.blank else float("nan")
        h = cp.blank.height / MM if cp.blank else float("nan")
        rows.append(f"{roll / DEG:.6f},{p[0]:.6f},{p[1]:.6f},{p[2]:.6f},{n[0]:.7f},{n[1]:.7f},"
                    f"{n[2]:.7f},{te / ARCSEC:.5f},{cp.gear_roll / DEG:.6f},{a:.5f},{h:.5f},"
                    f"{int(bool(ok))}")
    return "\n".join(rows) + "\n"


def _angle(n: np.ndarray, ref: tuple[float, float, float]) -> float:
    r = np.asarray(ref, float)
    r = r / np.linalg.norm(r)
    return math.degrees(math.acos(max(-1.0, min(1.0, float(n @ r)))))


def _row(label: str, p_mm, n) -> str:
    return (f"  {label:<18} ({p_mm[0]:9.3f}, {p_mm[1]:9.3f}, {p_mm[2]:8.3f})"
            f"   ({n[0]:8.4f}, {n[1]:8.4f}, {n[2]:8.4f})")


def _print_table2() -> None:
    for key, (p, n) in TABLE2.items():
        print(_row(_TABLE2_LABELS[key], p, n))


def run(args: argparse.Namespace) -> int:
    from ..geometry import pitch_cone_from_design

    if args.method == "tca" and args.spiral_angle_deg is not None:
        raise DesignError(
            "--spiral-angle-deg: the machine settings are for one spiral angle; use"
            " --method pitch-cone to vary it"
        )
    out = prepare_out_dir(args.out) if args.out is not None else None
    design = geometry_from_args(args)  # the geometry tables are enough
    side = args.side or design.side
    if args.method == "tca":
        _require_tca_tables(args, design, side)
    beta = None if args.spiral_angle_deg is None else args.spiral_angle_deg * DEG
    pc = pitch_cone_from_design(design, pinion_spiral_angle=beta)
    if args.method == "pitch-cone":
        for flag, given in (("--sensitivity", args.sensitivity),
                            ("--paint-um", args.paint_um is not None),
                            ("--strict-blank", args.strict_blank)):
            if given:
                raise DesignError(f"{flag}: needs the tooth contact analysis (--method tca);"
                                  " the pitch-cone mesh has no flanks to paint or to leave")
        return _run_pitch_cone(args, design, side, pc)
    if args.sensitivity:
        return _run_sensitivity(args, design, side, out)
    return _run_tca(args, design, side, pc, out)


def _require_tca_tables(args: argparse.Namespace, design: GeometryDesign, side: str) -> None:
    """The drive TCA of a design file needs [pinion_machine] as well: say so with what the
    file is enough for (the coast flank's table is named by the library)."""
    from ..errors import MissingTablesError

    if args.design and side == "drive" and design.pinion_machine is None:
        raise MissingTablesError(
            f"design file {args.design!r}", ("pinion_machine",), user="hypoid-exu tca",
            hint="hypoid-exu tca --method pitch-cone needs only [gearset] and [gear_machine]")


def _run_pitch_cone(args: argparse.Namespace, design: GeometryDesign, side: str,
                    pc: PitchCone) -> int:
    pc_normal = pc.normal(side)
    if args.json:
        print_json({"design": design.name, "method": "pitch_cone", "side": side,
                    "pitch_cone_point_mm": [float(v) / MM for v in pc.point],
                    "pitch_cone_normal": [float(v) for v in pc_normal],
                    "pitch_cone": pc.to_dict()})
        return 0
    print(f"{design.name}: pitch-cone mesh ({side}), pinion spiral angle"
          f" {pc.pinion_spiral_angle / DEG:.3f} deg, pressure angle"
          f" {pc.pressure_angle / DEG:.2f} deg")
    print("  method              point [mm]                          normal")
    print(_row("ours pitch cone", pc.point / MM, pc_normal))
    if has_paper_reference(design) and args.spiral_angle_deg is None:
        _print_table2()  # the paper's rows are for its own gear set at 46 deg
    print(f"  gear spiral {pc.gear_spiral_angle / DEG:.3f} deg, pitch angles"
          f" {pc.pinion_pitch_angle / DEG:.3f} / {pc.gear_pitch_angle / DEG:.3f} deg")
    return 0


def _run_tca(args: argparse.Namespace, design: GeometryDesign, side: str, pc: PitchCone,
             out: Path | None) -> int:
    from ..design.spec import GearSetDesign
    from ..mesh.path_vectors import tca_mesh_vectors
    from ..progress import span
    from ..tca import run_tca
    from ..tca.pattern import contact_pattern

    paint = _paint(args)
    with progress_bar("tca", quiet=args.quiet) as bar:
        report(bar, 0.0)
        res = run_tca(design, side=side, strict_blank=args.strict_blank)
        report(bar, 0.2)
        pattern = contact_pattern(design, paint=paint, side=side, progress=span(bar, 0.2, 0.9))
        if out is not None:
            from ..geometry.surfaces import tooth_surfaces
            from ..plotting.pattern import save_pattern_figure
            from ..plotting.tca import save_tca_figures
            from ..report.tables import staged_outputs

            with staged_outputs(out) as stage:  # the figures and the path: all or none
                save_tca_figures(res, stage, tooth_surfaces(design, side=side).blank)
                save_pattern_figure(pattern, stage / "tca_pattern.png")
                write_text_atomic(stage / "tca_path.csv", path_csv(res))
        report(bar, 1.0)
    if args.json:
        d = res.to_dict()
        d["design"] = design.name
        d["method"] = "tca"
        d["pattern"] = pattern.to_dict()
        d["curvature"] = pattern.curvature.to_dict()
        if isinstance(design, GearSetDesign):  # the bodies place the centroids
            mv = tca_mesh_vectors(design, res)
            d["mesh_h1_mean"] = mv.h1_mean.tolist()  # on-tooth points only
            d["mesh_h2_mean"] = mv.h2_mean.tolist()
            d["mesh_mean_points"] = int(np.count_nonzero(mv.on_tooth))
        else:  # a geometry-only design file: no bodies, no mesh vectors
            d["mesh_h1_mean"] = d["mesh_h2_mean"] = None
            d["mesh_mean_points"] = int(np.count_nonzero(res.path_on_tooth))
        print_json(d)
        return 0
    _print_tca(design, side, res, pc)
    _print_pattern(pattern)
    if out is not None:
        print(f"  wrote {out / 'tca_te.png'}, {out / 'tca_contact_path.png'},"
              f" {out / 'tca_pattern.png'}, {out / 'tca_path.csv'}")
    return 0


def _run_sensitivity(args: argparse.Namespace, design: GeometryDesign, side: str,
                     out: Path | None) -> int:
    import json

    from ..studies.assembly_sensitivity import assembly_sensitivity

    paint = _paint(args)
    with progress_bar("tca --sensitivity", quiet=args.quiet) as bar:
        table = assembly_sensitivity(design, paint=paint, side=side, progress=bar)
    d = table.to_dict()
    if out is not None:
        from ..report.tables import staged_outputs

        with staged_outputs(out) as stage:
            write_text_atomic(stage / "tca_sensitivity.json", json.dumps(d, indent=1) + "\n")
    if args.json:
        print_json(d)
        return 0
    print(sensitivity_text(table))
    if out is not None:
        print(f"  wrote {out / 'tca_sensitivity.json'}")
    return 0


def sensitivity_text(table: AssemblySensitivity) -> str:
    """The V-H table for people: one column per assembly error, per 0.01 mm / 0.01 deg."""
    rows = table.rows
    heads = {"offset_error_mm": "dE", "pinion_axial_error_mm": "dP",
             "gear_axial_error_mm": "dG", "shaft_angle_error_deg": "dSigma"}
    steps = ", ".join(f"{heads[r.key]} ±{r.step / (DEG if r.key.endswith('deg') else MM):g}"
                      f" {'deg' if r.key.endswith('deg') else 'mm'}" for r in rows)
    lines = [f"{table.design_name}: V-H sensitivity ({table.side}, paint"
             f" {table.paint / UM:.2f} µm); central differences, steps {steps}; values per"
             " 0.01 mm (dE, dP, dG) or 0.01 deg (dSigma)",
             f"  base: pattern centroid {table.base_centroid[0]:.1f} % toe->heel,"
             f" {table.base_centroid[1]:.1f} % root->top; contact ratio"
             f" {table.base_contact_ratio:.3f}",
             f"  {'quantity':<34}" + "".join(f"{heads[r.key]:>11}" for r in rows)]

    def line(label: str, values: list[float | None], fmt: str = "{:+11.3f}") -> None:
        cells = "".join("       null" if v is None else fmt.format(v) for v in values)
        lines.append(f"  {label:<34}{cells}")

    line("centroid toe->heel [%]", [r.centroid[0] for r in rows])
    line("centroid root->top [%]", [r.centroid[1] for r in rows])
    line("path direction [deg]", [r.bias / DEG for r in rows])
    line("TE p-p [arcsec]", [r.te_peak_to_peak / ARCSEC for r in rows])
    line("TE p-p, blank rule [arcsec]", [None if r.te_peak_to_peak_strict is None
                                         else r.te_peak_to_peak_strict / ARCSEC for r in rows])
    line("contact ratio [-]", [r.contact_ratio for r in rows], "{:+11.4f}")
    line("backlash, gear rotation [arcsec]", [r.backlash / ARCSEC for r in rows])
    line("backlash along the normal [µm]", [r.backlash_normal / UM for r in rows])
    for axis, name in enumerate("xyz"):
        line(f"mesh point {name} [mm]", [float(r.mesh_point[axis]) / MM for r in rows])
    line("mesh normal turns by [deg]", [r.normal_angle / DEG for r in rows], "{:11.3f}")
    if table.base_critical_hz is not None:
        for k, (mode, f) in enumerate(zip(table.critical_modes, table.base_critical_hz,
                                          strict=True)):
            line(f"mode {mode} ({f:.1f} Hz) [Hz]",
                 [None if r.critical_hz is None else float(r.critical_hz[k]) for r in rows])
    else:
        lines.append("  critical modes: the design has no bodies (a geometry-only file)")
    return "\n".join(lines)


#: Gleason's marking-compound layer, 0.00025 in [µm]
_DEFAULT_PAINT_UM = 6.35


def _paint(args: argparse.Namespace) -> float:
    """The paint layer of ``--paint-um`` [m]."""
    value = _DEFAULT_PAINT_UM if args.paint_um is None else args.paint_um
    if not (math.isfinite(value) and value > 0.0):
        raise DesignError(f"--paint-um {value!r}: expected a paint layer > 0 [µm]")
    return float(value) * UM


def _print_pattern(pattern: ContactPattern) -> None:
    c, e = pattern.curvature, pattern.mean_ellipse
    print(f"  relative curvature at the mean contact: kappa_a {c.kappa_a:.4g} 1/m,"
          f" kappa_b {c.kappa_b:.4g} 1/m (ratio {c.kappa_b / c.kappa_a:.0f})")
    print(f"  contact ellipse at {pattern.paint / UM:.2f} µm: semi-minor {e.minor_exact / MM:.3f}"
          f" mm (exact gap) / {e.minor_quadratic / MM:.3f} mm (curvature); semi-major"
          f" {e.major_exact / MM:.2f} mm (exact, toe {e.major_toe / MM:.2f} / heel"
          f" {e.major_heel / MM:.2f}{', cut by the tooth edge' if e.truncated else ''}) /"
          f" {e.major_quadratic / MM:.2f} mm (curvature)")
    print(f"  pattern: centroid {pattern.centroid[0]:.1f} % toe->heel,"
          f" {pattern.centroid[1]:.1f} % root->top; {pattern.length / MM:.1f} mm long,"
          f" {pattern.width / MM:.1f} mm wide; path bias {pattern.bias / DEG:+.1f} deg"
          f" (from root->top, + toward the heel); {100 * pattern.area_fraction:.0f} % of the"
          " tooth")


def _print_tca(design: GeometryDesign, side: str, res: TCAResult, pc: PitchCone) -> None:
    print(f"{design.name}: TCA ({side}), mean position = TE apex at pinion roll"
          f" {res.mean_pinion_roll / DEG:.4f} deg, gear roll {res.mean_gear_roll / DEG:.4f} deg")
    print("  method              point [mm]                          normal")
    print(_row("ours TCA", res.mean.point / MM, res.mean.normal))
    print(_row("ours pitch cone", pc.point / MM, pc.normal(side)))
    if side == "drive" and has_paper_reference(design):  # Table 2: the paper's drive side
        _print_table2()
        p_tca, n_tca = TABLE2["tca"]
        dist = float(np.linalg.norm(res.mean.point / MM - np.array(p_tca)))
        print(f"  TCA vs paper TCA row: |dr| = {dist:.3f} mm, normal angle"
              f" {_angle(res.mean.normal, n_tca):.3f} deg")
    a, b = res.transfer_rolls
    print(f"  ratio over one mesh cycle {res.ratio:.6f} (N2/N1 = {res.gear_teeth}/"
          f"{res.pinion_teeth}, by the transfer-point construction); TE peak-to-peak"
          f" {res.te_peak_to_peak / ARCSEC:.2f} arcsec;"
          f" transfer at {a / DEG:+.2f} / {b / DEG:+.2f} deg")
    spans = ", ".join(f"{lo / DEG:+.2f} to {hi / DEG:+.2f}" for lo, hi in res.on_tooth_intervals)
    if res.te_peak_to_peak_strict is None:
        gaps = ", ".join(f"{lo / DEG:+.2f} to {hi / DEG:+.2f}" for lo, hi in res.strict_gaps)
        strict = f"undefined: no pair on the tooth at {gaps} deg (a gap in contact)"
    else:
        strict = f"{res.te_peak_to_peak_strict / ARCSEC:.2f} arcsec"
    print(f"  pair on the tooth at {spans or 'no roll'} deg; TE peak-to-peak with pairs"
          f" touching on the tooth only: {strict}")
    if res.off_tooth:
        first = res.off_tooth[0]
        print(f"  note: {len(res.off_tooth)} working-cycle point(s) off the tooth, first at"
              f" {first.roll / DEG:+.2f} deg: {first.message}; kept in the TE and path, left"
              " out of the mean mesh vectors")
