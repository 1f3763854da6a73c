"""``hypoid-exu simulate``: Exudyn time-domain runs.

Three modes (one of the three flags is required): ``--te-harmonic`` (a harmonic TE per
frequency, compared with the linear FRF; ``--load-torque-Nm`` preloads the mesh),
``--te-broadband`` (one multi-sine run, FRF estimated from the data) and ``--speed-rpm``
(the driveline spinning at the pinion speed under the load torque:
:func:`hypoid_exu.studies.spinning.run_spinning`).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import DesignError
from ..progress import span, stage
from .common import add_design_arguments, design_from_args, prepare_out_dir, print_json
from .flags import flag_errors
from .progress_bar import progress_bar

if TYPE_CHECKING:  # the study imports exudyn: the CLI imports it only when it runs
    from ..studies.spinning import SpinningRun

#: default of --max-steps (hypoid_exu.planning.DEFAULT_MAX_STEPS, not imported here to
#: keep ``hypoid-exu --help`` light)
_DEFAULT_MAX_STEPS = 5_000_000
#: library parameter -> flag, for the messages of the planning and the runs
FLAGS = {"step": "--step", "duration": "--duration", "max_steps": "--max-steps",
         "resolution_hz": "--resolution-hz", "verbose": "--verbose", "form": "--form",
         "speed_rpm": "--speed-rpm", "load_torque": "--load-torque-Nm", "cycles": "--cycles",
         "settle_s": "--settle-s"}
#: default of --amplitude-um [um] (harmonic and broadband runs)
_DEFAULT_AMPLITUDE_UM = 1.0
#: default of --resolution-hz [Hz] (broadband runs)
_DEFAULT_RESOLUTION_HZ = 1.0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "simulate",
        help="Exudyn time integration: TE excitation vs linear FRF, or a spinning run",
        description="Integrates the Exudyn model (implicit generalized-alpha, rho_inf = 1)"
        " under a harmonic TE at each frequency (one run each) or one broadband multi-sine;"
        " the step follows the FRF slope at the excited frequency, the settling time the"
        " modal damping; the steady state is analysed with a coherent FFT.  With"
        " --speed-rpm the driveline spins at that pinion speed under the load torque, the"
        " mesh following the teeth (mesh table of the design), from the quasi-static loaded"
        " state; speed ratio, tooth drift, mesh force and its mesh orders, loaded TE and"
        " contact state are reported over whole mesh periods.")
    add_design_arguments(p)
    exc = p.add_mutually_exclusive_group(required=True)
    exc.add_argument("--te-harmonic", metavar="F1,F2,...",
                     help="excitation frequencies [Hz], one run each")
    exc.add_argument("--te-broadband", metavar="FMIN:FMAX",
                     help="one multi-sine run over the band [Hz]; FRF estimated from the data")
    exc.add_argument("--speed-rpm", metavar="RPM",
                     help="spinning run at this pinion speed [rpm] (> 0)")
    p.add_argument("--load-torque-Nm", metavar="T",
                   help="torque on the load [N m]: spinning runs (default [load]"
                   " mean_torque_Nm; negative loads the coast flanks) and the static preload"
                   " of --te-harmonic runs (default 0, the linear check)")
    p.add_argument("--amplitude-um", type=float, default=None,
                   help="TE amplitude per line (harmonic) or RMS (broadband) [um]; default"
                   f" {_DEFAULT_AMPLITUDE_UM:g}")
    p.add_argument("--form", "--connector", dest="form",
                   choices=("auto", "symbolic", "python"), default="auto",
                   help="mesh user-function form of harmonic and broadband runs (default"
                   " auto: symbolic when possible; spinning runs are always python)")
    p.add_argument("--step", type=float, metavar="S",
                   help="time step [s] (default: automatic, reported; spinning: the largest"
                   " step, rounded down to whole steps per mesh period, default 1e-5)")
    p.add_argument("--duration", type=float, metavar="S",
                   help="simulated time [s] (harmonic; default: settling + window)")
    p.add_argument("--resolution-hz", type=float, default=None,
                   help="broadband: line spacing [Hz] (default"
                   f" {_DEFAULT_RESOLUTION_HZ:g})")
    p.add_argument("--cycles", metavar="N",
                   help="spinning: mesh periods in the analysis window (>= 2; default 100)")
    p.add_argument("--settle-s", metavar="S",
                   help="spinning: settling time before the window [s] (>= 0; default: the"
                   " free transients of the linear model decay to 2 %%, at least 20 mesh"
                   " periods)")
    p.add_argument("--max-steps", type=float, default=_DEFAULT_MAX_STEPS, metavar="N",
                   help="refuse a run (per frequency) planned with more steps than this,"
                   f" before integrating (default {_DEFAULT_MAX_STEPS:.0e}: about a minute"
                   " with the symbolic linear mesh, about 8 min with the Python mesh"
                   " connector of spinning and contact-law runs)")
    p.add_argument("--out", metavar="DIR", help="folder for CSV, PNG and JSON files")
    p.add_argument("--no-plots", action="store_true", help="no PNG files")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--constant-torques", action="store_true",
                   help="spinning: keep the engine and load torques constant instead of"
                   " holding the speed with the governor (the driveline then slows down by"
                   " the power its vibration dissipates)")
    p.add_argument("--verbose", action="store_true", help="Exudyn's own solver output")
    p.add_argument("--quiet", action="store_true",
                   help="no progress bar (drawn on a terminal for runs over a second)")
    p.set_defaults(func=run)


def _frequencies(text: str) -> list[float]:
    try:
        freqs = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise DesignError(f"--te-harmonic {text!r}: expected comma-separated numbers"
                          " [Hz]") from None
    if not freqs:
        raise DesignError(f"--te-harmonic {text!r}: expected at least one frequency [Hz]")
    return freqs


def parse_band(text: str) -> tuple[float, float]:
    """``"50:4000"`` -> (50.0, 4000.0) [Hz]."""
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError:
        raise DesignError(f"--te-broadband {text!r}: expected FMIN:FMAX in Hz,"
                          " e.g. 50:4000") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise DesignError(f"--te-broadband {text!r}: expected 0 < FMIN < FMAX [Hz]")
    return lo, hi


def _positive(name: str, value: float | None, unit: str) -> None:
    if value is not None and not (math.isfinite(value) and value > 0):
        raise DesignError(f"{name} {value!r}: expected a finite number > 0 [{unit}]")


def _max_steps(value: float) -> int:
    if not (math.isfinite(value) and value >= 1 and value == int(value)):
        raise DesignError(f"--max-steps {value!r}: expected a whole number >= 1")
    return int(value)


def _number(flag: str, text: str | None, expected: str) -> float | None:
    """The float of a flag's text (None if the flag was not given); non-numbers refused."""
    if text is None:
        return None
    try:
        return float(text)
    except ValueError:
        raise DesignError(f"{flag} {text!r}: expected {expected}") from None


def _speed_rpm(text: str) -> float:
    what = "a finite number > 0 [rpm]"
    value = _number("--speed-rpm", text, what)
    if value is None or not (math.isfinite(value) and value > 0.0):
        raise DesignError(f"--speed-rpm {text!r}: expected {what}")
    return value


def _load_torque(text: str | None) -> float | None:
    what = "a finite number [N m]"
    value = _number("--load-torque-Nm", text, what)
    if value is not None and not math.isfinite(value):
        raise DesignError(f"--load-torque-Nm {text!r}: expected {what}")
    return value


def _cycles(text: str | None) -> int | None:
    what = "a whole number >= 2 [mesh periods]"
    value = _number("--cycles", text, what)
    if value is None:
        return None
    if not (math.isfinite(value) and value >= 2 and value == int(value)):
        raise DesignError(f"--cycles {text!r}: expected {what}")
    return int(value)


def _settle_s(text: str | None) -> float | None:
    what = "a finite number >= 0 [s]"
    value = _number("--settle-s", text, what)
    if value is not None and not (math.isfinite(value) and value >= 0.0):
        raise DesignError(f"--settle-s {text!r}: expected {what}")
    return value


def _refuse(mode: str, flags: dict[str, bool], why: dict[str, str] | None = None) -> None:
    """One line for the first flag given that ``mode`` does not take (and why, if known)."""
    for flag, given in flags.items():
        if given:
            reason = (why or {}).get(flag)
            raise DesignError(f"{flag} does not apply to {mode} runs"
                              + (f" ({reason})" if reason else ""))


def _refuse_other_modes(args: argparse.Namespace, *, amp: float | None,
                        cycles: int | None, settle_s: float | None) -> None:
    """Each flag that belongs to another mode than the one chosen is refused, before any
    design is loaded: nothing given on the command line is silently ignored."""
    resolution = args.resolution_hz is not None
    if args.speed_rpm is not None:
        _refuse("--speed-rpm (spinning)", {
            "--amplitude-um": amp is not None, "--duration": args.duration is not None,
            "--form": args.form != "auto", "--resolution-hz": resolution})
    elif args.te_harmonic is not None:
        _refuse("--te-harmonic", {
            "--cycles": cycles is not None, "--settle-s": settle_s is not None,
            "--resolution-hz": resolution, "--constant-torques": args.constant_torques},
            {"--resolution-hz": "it is the line spacing of --te-broadband"})
    else:
        if args.load_torque_Nm is not None:
            raise DesignError("--load-torque-Nm with --te-broadband: not supported (a"
                              " preload applies to --te-harmonic and --speed-rpm runs)")
        _refuse("--te-broadband", {
            "--cycles": cycles is not None, "--settle-s": settle_s is not None,
            "--duration": args.duration is not None,
            "--constant-torques": args.constant_torques},
            {"--duration": "broadband runs wait for the modal decay and record two"
                           " periods of the multi-sine"})


def run(args: argparse.Namespace) -> int:
    with flag_errors(FLAGS):
        amp = args.amplitude_um
        _positive("--amplitude-um", amp, "um")
        _positive("--step", args.step, "s")
        _positive("--duration", args.duration, "s")
        _positive("--resolution-hz", args.resolution_hz, "Hz")
        max_steps = _max_steps(args.max_steps)
        load_torque = _load_torque(args.load_torque_Nm)
        cycles, settle_s = _cycles(args.cycles), _settle_s(args.settle_s)
        speed = _speed_rpm(args.speed_rpm) if args.speed_rpm is not None else 0.0
        _refuse_other_modes(args, amp=amp, cycles=cycles, settle_s=settle_s)
        # the frequencies too are checked before the design is loaded and --out created
        freqs = _frequencies(args.te_harmonic) if args.te_harmonic is not None else []
        band = (parse_band(args.te_broadband) if args.te_broadband is not None
                else (0.0, 0.0))
        amp = _DEFAULT_AMPLITUDE_UM if amp is None else amp
        design = design_from_args(args)
        # a bad --out fails now, not after the runs; the files are written all or none
        out = prepare_out_dir(args.out) if args.out is not None else None
        from ..studies.prechecks import check_run

        check_run(design, load_torque=load_torque, load_label="--load-torque-Nm",
                  amplitude=None if args.speed_rpm is not None else amp * 1e-6,
                  amplitude_label="--amplitude-um")
        if args.speed_rpm is not None:
            return _spinning(args, design, out, speed=speed, load_torque=load_torque,
                             cycles=cycles, settle_s=settle_s, max_steps=max_steps)
        if args.te_broadband is not None:
            return _broadband(args, design, out, amp, max_steps, band)
        return _harmonic(args, design, out, amp, max_steps, freqs,
                         load_torque=0.0 if load_torque is None else load_torque)


def _connector_note(args: argparse.Namespace, used: str, reason: str) -> None:
    """One line when the connector asked for ("auto": symbolic when possible) is not the
    one built, and why: on stdout, or on stderr beside --json."""
    if args.form == used or not reason:
        return
    line = (f"note: mesh connector {used}, not the faster symbolic one that --form"
            f" {args.form} prefers: {reason}")
    if args.json:
        print(f"hypoid-exu simulate: {line}", file=sys.stderr)
    else:
        print(f"  {line}")


def _broadband(args: argparse.Namespace, design: Any, out: Path | None, amp: float,
               max_steps: int, band: tuple[float, float]) -> int:
    from ..report.time_domain_outputs import write_broadband_outputs
    from ..studies.broadband import run_broadband

    resolution = (_DEFAULT_RESOLUTION_HZ if args.resolution_hz is None
                  else args.resolution_hz)
    with progress_bar(f"simulate {band[0]:g}-{band[1]:g} Hz", quiet=args.quiet) as bar:
        res = run_broadband(design, band, rms=amp * 1e-6, resolution_hz=resolution,
                            form=args.form, step=args.step, max_steps=max_steps,
                            verbose=args.verbose, progress=span(bar, 0.0, 0.95 if out else 1))
        stage(bar, "writing the files")
        files = (write_broadband_outputs(res, design.name, out, plots=not args.no_plots)
                 if out else [])
    if args.json:
        _connector_note(args, res.response.form, res.response.form_reason)
        print_json({"design": design.name, **res.to_dict(), "files": files})
        return 0
    print(f"design {design.name}: broadband {band[0]:g}-{band[1]:g} Hz,"
          f" {res.response.steps} steps of {res.response.step:.3g} s,"
          f" {res.response.wall_s:.1f} s wall, connector {res.response.form}")
    _connector_note(args, res.response.form, res.response.form_reason)
    print(f"  H1 exists on lines {res.resolution_hz:g} Hz apart; each mode is compared at the"
          " line nearest to it, with the modal FRF there, and the resonance's own top is"
          " given beside it")
    for pk in res.peaks:
        top = ""
        if "resonance_abs" in pk:
            top = (f"; the resonance tops {pk['resonance_abs'] * 1e-6:.3f} N/um at"
                   f" {pk['resonance_hz']:.2f} Hz, the line is"
                   f" {-100 * pk['line_below_resonance']:.1f} % below it")
        print(f"  mode at {pk['peak_hz']:8.2f} Hz, line {pk['line_hz']:8.2f} Hz: |H1|"
              f" {pk['estimate_abs'] * 1e-6:9.3f} vs modal {pk['reference_abs'] * 1e-6:9.3f}"
              f" N/um ({100 * pk['relative_error']:+.3f} %){top}")
    return 0


def _harmonic(args: argparse.Namespace, design: Any, out: Path | None, amp: float,
              max_steps: int, freqs: list[float], *, load_torque: float) -> int:
    from ..linear import build_linear_system
    from ..report.time_domain_outputs import write_harmonic_outputs
    from ..studies.harmonic import run_harmonic_study

    with progress_bar(f"simulate {len(freqs)} frequencies", quiet=args.quiet) as bar:
        study = run_harmonic_study(design, freqs, amplitude=amp * 1e-6,
                                   form=args.form, step=args.step,
                                   duration=args.duration, max_steps=max_steps,
                                   load_torque=load_torque, verbose=args.verbose,
                                   progress=span(bar, 0.0, 0.95 if out else 1))
        files = []
        if out:
            stage(bar, "writing the files")
            files = write_harmonic_outputs(study, build_linear_system(design), out,
                                           plots=not args.no_plots)
    reason = study.runs[0].response.form_reason if study.runs else ""
    if args.json:
        _connector_note(args, study.form, reason)
        print_json({**study.to_dict(), "files": files})
        return 0
    contact = any(r.contact is not None for r in study.runs)  # a one-sided law's runs
    print(f"design {design.name}: TE {amp:g} um, connector {study.form}, law"
          f" {study.law}, preload {study.load_torque:g} N m")
    _connector_note(args, study.form, reason)
    # the linear law must match the FRF (a verification error); the contact law differs
    # from it by the nonlinear effect
    print("   f [Hz]   |F_d| Exudyn [N]  |F_d| FRF [N]"
          + ("  1st harmonic vs linear FRF  phase diff [deg]" if contact
             else "   rel. err   phase [deg]")
          + "     steps    step [s]"
          + ("   mean F [N]  AC RMS [N]   loss  coast   H1, H2, H3 [N]" if contact else ""))
    for r in study.runs:
        c = r.comparison.mesh_force
        versus = (f"{100 * c.relative_error:+24.1f} %  {c.phase_error_deg:+16.4f}" if contact
                  else f"{c.relative_error:+9.2e}  {c.phase_error_deg:+11.4f}")
        line = (f"  {r.comparison.freq_hz:7.5g}  {c.amplitude:15.5g}  {c.amplitude_frf:13.5g}"
                f"  {versus}  {r.response.steps:8d}  {r.response.step:10.3g}")
        if r.contact is not None:
            k = r.contact
            line += (f"  {k.mean:11.5g}  {k.rms_ac:10.4g}  {k.contact_loss_fraction:5.3f}"
                     f"  {k.coast_contact_fraction:5.3f}   "
                     + ", ".join(f"{h:.4g}" for h in k.harmonics))
        print(line)
        for note in r.notes:
            print(f"    note: {note}")
    if contact:
        print("  (contact law: |F_d| Exudyn is the 1st harmonic H1 of the mesh force, and its"
              " difference from the linear FRF is the nonlinear effect of the contact, not"
              " an error; loss/coast = fraction of the window without contact / on the"
              " coast flank)")
    if files:
        print(f"wrote {len(files)} files to {args.out}")
    return 0


def _spinning(args: argparse.Namespace, design: Any, out: Path | None, *, speed: float,
              load_torque: float | None, cycles: int | None, settle_s: float | None,
              max_steps: int) -> int:
    from ..report.spinning_outputs import write_spinning_outputs
    from ..studies.spinning import DEFAULT_CYCLES, HOLD_SPEED, run_spinning

    with progress_bar(f"simulate {speed:g} rpm", quiet=args.quiet) as bar:
        res = run_spinning(design, speed_rpm=speed, load_torque=load_torque,
                           cycles=DEFAULT_CYCLES if cycles is None else cycles,
                           settle_s=settle_s, step=args.step, max_steps=max_steps,
                           governor=None if args.constant_torques else HOLD_SPEED,
                           verbose=args.verbose, progress=span(bar, 0.0, 0.95 if out else 1))
        stage(bar, "writing the files")
        files = write_spinning_outputs(res, out, plots=not args.no_plots) if out else []
    if args.json:
        print_json({**res.to_dict(), "files": files})
        return 0
    for line in _spinning_text(res, cycles=round(res.window_s * res.mesh_frequency_hz)):
        print(line)
    if files:
        print(f"wrote {len(files)} files to {args.out}")
    return 0


def _spinning_text(run: SpinningRun, *, cycles: int) -> list[str]:
    """Lines for people from a spinning run (rpm, arcsec and µm at this edge)."""
    from ..units import ARCSEC, UM

    table = run.mesh.table
    kin = table.gear_teeth / table.pinion_teeth
    ratio = run.mean_speed_ratio
    rpm_mean = run.pinion_speed_mean * 30.0 / math.pi
    governed = math.isfinite(run.governor_torque)
    orders = "   ".join(f"{k}: {a:.4g} N" for k, a in enumerate(
        run.mesh_force_order_amplitudes, start=1))
    spectrum = run.mesh_force_orders
    largest = 1 + max(range(len(spectrum)), key=spectrum.__getitem__)
    k_p = run.pair_stiffness
    lines = [
        f"design {run.design_name}: spinning at {run.pinion_speed_rpm:g} rpm (mean"
        f" {rpm_mean:.6g} rpm, mesh frequency {run.mesh_frequency_hz:.5g} Hz"
        f" at the mean), load {run.load_torque:g} N m, law {run.law}",
        f"  speed           mean {rpm_mean:.6g} rpm, "
        + (f"held by the governor ({run.governor_torque:.3g} N m on the engine,"
           f" {run.governor_torque * run.pinion_speed_mean:.3g} W dissipated)"
           if governed else "constant torques"),
        f"  speed ratio     {ratio:.8f}  (N2/N1 = {kin:.8f}, relative error"
        f" {ratio / kin - 1:+.2e})",
        f"  tooth drift     {run.tooth_drift_pitches:+.2e} gear pitches over {cycles} tooth"
        f" passes ({run.window_s:.4g} s)",
        f"  mesh force      mean {run.tooth_force_mean:.6g} N, AC RMS"
        f" {run.mesh_force_rms_ac:.4g} N"
        + ("" if math.isnan(run.torque_balance)
           else f"; torque balance mean F·λ2 / T_L = {run.torque_balance:.5f}"),
        f"  mesh orders     {orders}  ({100 * run.mesh_order_power_fraction:.2f} % of the AC"
        " power on whole mesh orders)",
        f"  largest order   {largest}: {spectrum[largest - 1]:.4g} N (orders 1-"
        f"{len(spectrum)}: " + ", ".join(f"{a:.3g}" for a in spectrum) + " N)",
        f"  loaded TE       {run.loaded_te_pp / ARCSEC:.4g} arcsec p-p"
        f" ({run.loaded_te_pp_normal / UM:.4g} um along the normal)",
        f"  contact         loss {run.contact_loss_fraction:.4f}, coast"
        f" {run.coast_contact_fraction:.4f}, pairs in contact {run.pairs_in_contact_mean:.3f},"
        f" loaded past the blank edge {run.edge_loaded_fraction:.4f} (fractions of the"
        " window)",
        "  pair stiffness  " + ("- (linear law: K_m at the mean point)" if k_p is None
                                else f"{k_p:.4g} N/m"),
        f"  run             {run.steps} steps of {run.step:.3g} s, settle"
        f" {run.settle_s:.4g} s, window {run.window_s:.4g} s, {run.wall_s:.1f} s wall",
    ]
    lines += [f"  note: {n}" for n in run.notes]
    return lines
