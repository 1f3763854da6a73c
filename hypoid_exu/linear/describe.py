"""Words for a mode shape, in the vocabulary of Table 4 of the paper.

A mode is called "out-of-phase torsion" when it stores a noticeable share of its strain
energy in the mesh (the gear pair twists against itself); the other words name the
body motions that carry a noticeable share of the kinetic energy.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["describe_mode", "DOF_WORDS"]

#: how each coordinate's motion is called (S_l axes: y = own axis, z = vertical)
DOF_WORDS: dict[str, str] = {
    "x1": "pinion lateral translation",
    "y1": "pinion axial translation",
    "z1": "pinion vertical translation",
    "wx1": "pinion pitch motion",
    "wz1": "pinion yaw motion",
    "x2": "gear transverse motion",
    "y2": "gear axial translation",
    "z2": "gear transverse motion",
    "wx2": "gear pitch motion",
    "wz2": "gear yaw motion",
}
_TORSION = ("wE", "wy1", "wo", "wy2")
_MESH_SHARE = 0.01  # mesh strain-energy fraction that makes a gear-pair torsion mode
_KINETIC_SHARE = 0.05  # kinetic-energy fraction for a motion to be named
_BENDING_SHARE = 0.08  # bending strain-energy fraction that names the body's yaw/pitch
_MAX_MOTIONS = 3  # at most this many body motions are named, largest first


def describe_mode(kinetic: NDArray[np.float64], strain: NDArray[np.float64],
                  dof_labels: tuple[str, ...]) -> str:
    """Description of a mode in the words of Table 4.

    Parameters
    ----------
    kinetic : numpy.ndarray
        Kinetic-energy fraction of each coordinate [-] (sums to 1).
    strain : numpy.ndarray
        Strain-energy fractions of the seven groups of Fig. 5 [-].
    dof_labels : tuple of str
        Names of the coordinates, as ``hypoid_exu.linear.DOF_LABELS``.

    Returns
    -------
    str
        E.g. "out-of-phase torsion, pinion yaw motion".
    """
    ke = dict(zip(dof_labels, kinetic, strict=True))
    words: list[str] = []
    torsion = sum(ke[d] for d in _TORSION)
    if strain[6] >= _MESH_SHARE:
        words.append("out-of-phase torsion")
    elif torsion >= 0.3:
        main = max(_TORSION, key=lambda d: ke[d])
        words.append({"wE": "engine torsion", "wy1": "pinion torsion",
                      "wo": "load torsion", "wy2": "gear torsion"}[main])
    named: dict[str, float] = {}
    for dof, word in DOF_WORDS.items():
        named[word] = named.get(word, 0.0) + ke[dof]
    for body, group in (("pinion", 4), ("gear", 5)):
        if strain[group] >= _BENDING_SHARE:
            yaw, pitch = ke[f"wz{1 if body == 'pinion' else 2}"], ke[
                f"wx{1 if body == 'pinion' else 2}"]
            word = f"{body} yaw motion" if yaw >= pitch else f"{body} pitch motion"
            named[word] = max(named[word], _KINETIC_SHARE)
    chosen = [w for w, share in sorted(named.items(), key=lambda kv: -kv[1])
              if share >= _KINETIC_SHARE][:_MAX_MOTIONS]
    words.extend(chosen)
    if not words:
        words.append("coupled motion")
    return ", ".join(words)
