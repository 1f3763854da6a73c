"""Values printed in the paper (Cheng & Lim, J. Sound Vib. 2001), for side-by-side reports."""

from __future__ import annotations

__all__ = ["TABLE4", "TABLE2", "has_paper_reference"]

#: Table 4: mode number -> (T_r, frequency [Hz], description)
TABLE4: dict[int, tuple[float, float, str]] = {
    2: (0.013, 206.3, "Out-of-phase torsion, pinion and gear axial translation"),
    4: (0.021, 351.8, "Out-of-phase torsion, pinion axial translation and gear transverse motion"),
    8: (0.084, 799.8, "Out-of-phase torsion, gear yaw motion, and pinion axial and vertical "
                      "translation"),
    12: (0.367, 1419.7, "Out-of-phase torsion, pinion yaw motion, and pinion axial and vertical "
                        "translations"),
    14: (1.000, 3120.8, "Out-of-phase torsion, pinion yaw motion"),
}

#: Table 2: method -> (point [mm], normal as printed)
TABLE2: dict[str, tuple[tuple[float, float, float], tuple[float, float, float]]] = {
    "pitch_cone": ((-40.31, 142.31, 2.532), (-0.1896, -0.7468, -0.6474)),
    "tca": ((-40.32, 140.51, 2.702), (-0.1797, -0.7448, -0.6426)),
}


def has_paper_reference(design) -> bool:
    """True for the paper's baseline designs: a shipped ``cheng-lim-2001*`` preset,
    unchanged (an edited copy that kept the name is not compared with the paper)."""
    from ..design.presets import load_preset, preset_names

    name = design.name
    if not name.startswith("cheng-lim-2001") or name not in preset_names():
        return False
    return load_preset(name) == design
