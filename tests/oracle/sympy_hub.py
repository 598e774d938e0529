"""The hub as both SymPy oracles build it (kane_model.py by hand, model_bridge.py from the model
files): inertial frame N and origin O, hub frame B oriented by the MRP sigma_BN, point B, and the
kinematic equations of its coordinates. Nothing of generator/ is used.

- q: r_BN_N (3), MRP sigma_BN (3); the N->B orientation is set from the quaternion that
  corresponds to the MRP (beta0 = (1-s.s)/(1+s.s), beta = 2 s/(1+s.s)), with SymPy's own
  quaternion convention (checked in kane_model.check_sympy_conventions), so the MRP -> DCM map is
  not the runtime's formula typed again.
- u: v_BN_N (N components), omega_BN_B (B components).
"""
import sympy as sp
from sympy.physics.mechanics import Point, ReferenceFrame, dynamicsymbols


def vec(frame, comps):
    return comps[0] * frame.x + comps[1] * frame.y + comps[2] * frame.z


class Hub:
    def __init__(self, r, s, uv, uw):
        self.r, self.s, self.uv, self.uw = r, s, uv, uw
        self.N, self.B = ReferenceFrame("N"), ReferenceFrame("B")
        ss = s[0] ** 2 + s[1] ** 2 + s[2] ** 2
        beta = (sp.expand(1 - ss), 2 * s[0], 2 * s[1], 2 * s[2])
        self.B.orient_quaternion(self.N, tuple(b / (1 + ss) for b in beta))
        self.B.set_ang_vel(self.N, vec(self.B, uw))  # after orienting (orienting overwrites it)
        self.O = Point("O")
        self.O.set_vel(self.N, 0)
        self.point = Point("B")
        self.point.set_pos(self.O, vec(self.N, r))
        self.point.set_vel(self.N, vec(self.N, uv))

    def kinematic_equations(self):
        """r' = v_BN_N and the MRP kinematics sigma' = ((1 - s.s) I + 2 s~ + 2 s s^T) omega / 4."""
        t, r, s, uv = dynamicsymbols._t, self.r, self.s, self.uv
        sv = sp.Matrix(s)
        ss = s[0] ** 2 + s[1] ** 2 + s[2] ** 2
        skew = sp.Matrix([[0, -s[2], s[1]], [s[2], 0, -s[0]], [-s[1], s[0], 0]])
        sdot = ((1 - ss) * sp.eye(3) + 2 * skew + 2 * sv * sv.T) * sp.Matrix(self.uw) / 4
        return [r[i].diff(t) - uv[i] for i in range(3)] + [s[i].diff(t) - sdot[i] for i in range(3)]
