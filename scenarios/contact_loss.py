"""Scenario: contact loss of a lightly preloaded mesh near the 1420 Hz mode (Wang & Lim).

What: the explicit baseline cheng-lim-2001 with the contact law (``[mesh] law =
"contact"``, normal backlash 50 µm: the teeth cannot pull, and once they separate they
fly free until the coast flanks close the backlash) under a harmonic TE of 1 µm at
1419.7 Hz (mode 12), from the static preloaded state (the 2001 model's fixed mesh,
c = −(vᵀq + ε), with the one-sided law; hypoid_exu.studies.harmonic.run_harmonic).
Two preloads: light (50 N m on the load) and heavy (5000 N m).  Then the criterion of
Wang & Lim: contact loss begins where the dynamic mesh force amplitude reaches the mean
mesh force.  The linear prediction of the amplitude, |F_δ/ε|(f)·|ε|, against the static
mean force T_L/|λ₂| gives the threshold preload T* = |F_δ/ε|·|ε|·|λ₂| (595 N m); runs at
0.7 T* and 1.4 T* must lose contact and keep it, respectively.
Expected outcome: light preload: contact lost (loss fraction > 0, measured 0.51), the
1st harmonic of the tooth force well below the linear prediction (< 50 % of it;
measured 480 N vs 5320 N), 2nd and 3rd harmonics present (> 5 % of the 1st; measured
247 and 57 N); heavy preload: no contact loss and the 1st harmonic within 1 % of the
linear FRF (measured 7e-5); every run: mean force = T_L/|λ₂| within 1 % (the time
average of the motion is the static balance; measured 0.33 % at 50 N m, < 0.01 % at
the others); criterion: at 0.7 T* and 1.4 T* the runs lose contact (measured 0.22 of the
window, 1st harmonic 0.74 of the linear) and keep it (1.00002 of the linear).
The light-preload response at 1 µm is not periodic: the teeth rattle through the
backlash, and the numbers move by ±10 % from window to window and with the last bit of
an input (a backlash of 5e-5 vs 4.9999999999999996e-5 m gave a 1st harmonic of 368 vs
515 N and a loss fraction of 0.45 vs 0.52); the self-check therefore tests the
qualitative outcome only.  A reproducible contact-loss case is the 0.3 µm one of
docs/nonlinear.md.
Reference: hypoid_exu.linear.frequency_response with the same damping (C = βK) for the
linear prediction; Wang & Lim, Adv. Acoust. Vib. 2011, 583678 (first contact loss where
the dynamic mesh force reaches the mean mesh force).

``run(params) -> dict`` is a pure parameter function for
``exudyn.processing.ParameterVariation`` (params: load_torque_Nm, and optionally
freq_hz, amplitude_um, backlash_um, preset, connector; see ``DEFAULTS``).
Run: python scenarios/contact_loss.py [--parallel] [--json]
Exit code 0 if the self-check passes, 1 otherwise.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys

DEFAULTS: dict = {"preset": "cheng-lim-2001", "freq_hz": 1419.7, "amplitude_um": 1.0,
                  "backlash_um": 50.0, "form": "auto"}
LIGHT_NM, HEAVY_NM = 50.0, 5000.0
#: criterion preloads as fractions of the threshold T*: far enough from it that the
#: linear prediction decides (the nonlinear response near T* may have two branches)
CRITERION_FRACTIONS = (0.7, 1.4)
#: light preload: "well below" the linear prediction (measured 0.09 of it)
LIGHT_H1_MAX = 0.5
#: light preload: 2nd and 3rd harmonics "present" against the 1st (measured 0.51, 0.12)
HARMONIC_MIN = 0.05
#: heavy preload: the linear FRF comparison of the harmonic scenario (measured 7e-5)
HEAVY_TOL = 0.01
#: mean force against the static T_L/|λ₂|: the window mean of a periodic force over
#: whole periods (measured 0.33 % with contact loss at 50 N m, < 0.01 % without)
MEAN_TOL = 0.01


def _design(p: dict):
    from hypoid_exu.design import load_preset
    from hypoid_exu.units import UM

    d = load_preset(p["preset"])
    return dataclasses.replace(d, mesh=dataclasses.replace(
        d.mesh, law="contact", backlash=float(p["backlash_um"]) * UM))


def predict(params: dict | None = None) -> dict:
    """Pure, linear only: the Wang & Lim threshold of the contact-loss onset.

    Returns ``linear_amplitude_N`` = |F_δ/ε|(f)·|ε| [N], ``lever_arm2_m`` = |λ₂| of the
    mean point [m] and ``threshold_torque_Nm`` T* = amplitude·|λ₂| [N m]: the preload at
    which the static mean force T_L/|λ₂| equals the linear dynamic force amplitude.
    """
    from hypoid_exu.linear import build_linear_system, frequency_response
    from hypoid_exu.mesh.vectors import mesh_vectors

    p = {**DEFAULTS, **(params or {})}
    design = _design(p)
    frf = frequency_response(build_linear_system(design), [float(p["freq_hz"])])
    amp = float(abs(frf.mesh_force_per_te[0])) * float(p["amplitude_um"]) * 1e-6
    lever = abs(mesh_vectors(design).lever_arm2)
    return {"linear_amplitude_N": amp, "lever_arm2_m": lever,
            "threshold_torque_Nm": amp * lever}


def run(params: dict) -> dict:
    """Pure: one harmonic contact-law run at ``params["load_torque_Nm"]``.

    Returns the run's ``results[]`` entry of ``simulate --json`` (FRF comparison of the
    1st harmonic, ``mesh_force_mean_N``, ``mesh_force_rms_ac_N``,
    ``contact_loss_fraction``, ``coast_contact_fraction``, ``harmonics_N``) plus
    ``static_mean_force_N`` = T_L/|λ₂| [N] and the linear ``predict`` values.
    """
    from hypoid_exu.studies.harmonic import run_harmonic

    p = {**DEFAULTS, **params}
    design = _design(p)
    torque = float(p["load_torque_Nm"])
    r = run_harmonic(design, float(p["freq_hz"]), amplitude=float(p["amplitude_um"]) * 1e-6,
                     form=p["form"], load_torque=torque, progress=p.get("progress"))
    pred = predict(p)
    return {**r.to_dict(), **pred,
            "static_mean_force_N": abs(torque) / pred["lever_arm2_m"]}


def check(light: dict, heavy: dict, criterion: list[dict]) -> dict[str, bool]:
    """Self-check: description -> passed."""
    h1, h2, h3 = light["harmonics_N"]
    out = {
        "light: contact lost": light["contact_loss_fraction"] > 0.0,
        f"light: 1st harmonic < {LIGHT_H1_MAX:g} x linear":
            h1 < LIGHT_H1_MAX * light["linear_amplitude_N"],
        f"light: 2nd, 3rd harmonics > {HARMONIC_MIN:g} x 1st":
            min(h2, h3) > HARMONIC_MIN * h1,
        "heavy: contact kept": heavy["contact_loss_fraction"] == 0.0,
        f"heavy: linear FRF within {HEAVY_TOL:.0%}": abs(heavy["relative_error"]) < HEAVY_TOL,
    }
    for r in (light, heavy, *criterion):
        out[f"{r['load_torque_Nm']:g} N m: mean force = T_L/|lambda2| within"
            f" {MEAN_TOL:.0%}"] = (abs(r["mesh_force_mean_N"] / r["static_mean_force_N"] - 1)
                                   < MEAN_TOL)
    for r in criterion:
        predicted = r["linear_amplitude_N"] >= r["static_mean_force_N"]
        observed = r["contact_loss_fraction"] > 0.0
        out[f"criterion at {r['load_torque_Nm']:.4g} N m: loss predicted {predicted},"
            f" observed {observed}"] = predicted == observed
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="contact loss near the 1420 Hz mode, light vs"
                                 " heavy preload, Wang & Lim criterion")
    ap.add_argument("--parallel", action="store_true",
                    help="exudyn ParameterVariation with multiprocessing (2 workers)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    from hypoid_exu.cli.progress_bar import progress_bar, run_each

    # a bar on a terminal from the start (the imports and the linear prediction take
    # seconds), over the runs one after the other; none for the parallel variation
    with progress_bar("contact loss", quiet=args.parallel) as bar:
        from exudyn.processing import ParameterVariation

        threshold = predict()["threshold_torque_Nm"]
        torques = [LIGHT_NM, HEAVY_NM, *(f * threshold for f in CRITERION_FRACTIONS)]
        if args.parallel:
            _, results = ParameterVariation(run, parameters={"load_torque_Nm": torques},
                                            parameterFunctionData={}, useMultiProcessing=True,
                                            numberOfThreads=2, showProgress=False)
        else:
            results = run_each(run, "load_torque_Nm", torques, bar)
    light, heavy, *criterion = results
    checks = check(light, heavy, criterion)
    ok = all(checks.values())
    if args.json:
        print(json.dumps({"threshold_torque_Nm": threshold, "results": results,
                          "checks": checks, "passed": ok}))
        return 0 if ok else 1
    print(f"cheng-lim-2001, contact law, backlash {DEFAULTS['backlash_um']:g} um: TE"
          f" {DEFAULTS['amplitude_um']:g} um at {DEFAULTS['freq_hz']:g} Hz; linear |F_d|"
          f" {light['linear_amplitude_N']:.5g} N, threshold T* = {threshold:.4g} N m")
    print("  T_L [N m]  mean F [N]  T_L/l2 [N]  AC RMS [N]   loss   H1, H2, H3 [N]"
          "          H1/linear")
    for r in results:
        print(f"  {r['load_torque_Nm']:9.4g}  {r['mesh_force_mean_N']:10.5g}"
              f"  {r['static_mean_force_N']:10.5g}  {r['mesh_force_rms_ac_N']:10.4g}"
              f"  {r['contact_loss_fraction']:5.3f}   "
              + ", ".join(f"{h:.4g}" for h in r["harmonics_N"]).ljust(22)
              + f"  {r['harmonics_N'][0] / r['linear_amplitude_N']:.5f}")
    for name, passed in checks.items():
        print(f"  {'ok  ' if passed else 'FAIL'} {name}")
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
