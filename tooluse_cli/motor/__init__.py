"""Motor skills: discrete DMPs over the 7 arm joints and the PI^BB optimiser (numpy only).

Notation (Ijspeert et al. 2013), per joint, in phase time s = t / tau (tau = the duration):
    y   joint angle (rad), y0 its start (the current posture), g the goal posture,
    z   scaled velocity (tau * dy/dt),
    x   canonical phase, from 1 decaying to x_end: dx/ds = -alpha_x * x,
    f   forcing term  f(x) = alpha_z * beta_z * x * sum_i psi_i(x) w_i / sum_i psi_i(x),
        so a weight w_i is (roughly) a deflection in radians;
    dz/ds = alpha_z * (beta_z * (g - y) - z) + f,   dy/ds = z.
Parameters theta = [w (7 x n_basis, joint-major), g (7)] as one flat vector.
"""

from tooluse_cli.motor.dmp import DMP
from tooluse_cli.motor.gated import GatedPrimitives, parameters_at
from tooluse_cli.motor.pibb import PIBB

__all__ = ["DMP", "GatedPrimitives", "PIBB", "parameters_at"]
