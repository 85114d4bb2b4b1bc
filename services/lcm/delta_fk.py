"""delta_fk.py -- the Delta robot's forward kinematics of MODEL.md (the closure |B - E| = l3
of the three arms, solved by Newton from a guess) for the figure tool: the plate position
from the arm-side angles theta1..3 [rad], with MODEL.md's default geometry [m]."""
import math

import numpy as np

# MODEL.md's default geometry [m]: R_A, R_B, l4, l4r, l3.
GEOMETRY = {"R_A": 0.200, "R_B": 0.050, "l4": 0.350, "l4r": 0.030, "l3": 0.800}


def centres(theta, g=GEOMETRY):
    """The sphere centres C_i (base frame) with |p - C_i| = l3 (MODEL.md's closure)."""
    out = []
    for i in range(3):
        a = i * 2 * math.pi / 3
        th = theta[i]
        ax, ay, az = 0.0, -math.sin(th), math.cos(th)
        nx, ny, nz = 0.0, -math.cos(th), -math.sin(th)
        e = (g["l4"] * ax + g["l4r"] * nx,
             g["l4"] * ay + g["l4r"] * ny,
             g["R_A"] + g["l4"] * az + g["l4r"] * nz - g["R_B"])
        # base = R_y(a) v': x = x' cos a + z' sin a, z = -x' sin a + z' cos a
        out.append((e[0] * math.cos(a) + e[2] * math.sin(a), e[1],
                    -e[0] * math.sin(a) + e[2] * math.cos(a)))
    return np.array(out)


def fk(theta, guess=(0.0, -0.65, 0.0), g=GEOMETRY):
    c = centres(theta, g)
    p = np.array(guess, dtype=float)
    for _ in range(30):
        d = p - c
        f = (d * d).sum(axis=1) - g["l3"] ** 2
        J = 2 * d
        step = np.linalg.solve(J, f)
        p -= step
        if np.abs(step).max() < 1e-14:
            break
    return p
