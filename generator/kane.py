"""The shared Kane's-method engine: from a Model to symbolic equations, mass properties, energy.

Speeds are u = [v_BN_B; omega_BN_B; qDot] (inertial velocity of B and angular velocity of B, B
components, then the effector's rates). For each body with partial velocities V = dv/du and
partial angular velocities W = domega/du, the inertial accelerations are a = V x + a0 and
alpha = W x + alpha0 with x = du/dt (rDDot_BN_B, omegaDot_BN_B, qDDot). Kane's equations
F_r + F*_r = 0 then give M x = f with
    M = sum m V^T V + W^T I W          (symmetric by construction)
    f = F - sum m V^T a0 + W^T (I alpha0 + omega x I omega).
No equation is solved symbolically: M and f are kept, and the coordinate block is factored
numerically in the generated code.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from generator.model import ACTUATOR, DAMPER, Model

OMEGA = sp.Matrix([sp.Symbol(f"omega_BN_B_{i}") for i in range(3)])
V_B = sp.Matrix([sp.Symbol(f"v_BN_B_{i}") for i in range(3)])


def tilde(v: sp.Matrix) -> sp.Matrix:
    """Cross-product matrix: tilde(a) * b = a x b."""
    return sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


@dataclass
class Derivation:
    model: Model
    kane_terms: dict          # name -> sympy Matrix
    mass_properties: dict
    energy_momentum: dict
    body_poses: dict
    load_powers: dict


def derive(model: Model) -> Derivation:
    q = [c.q for c in model.coordinates]
    u = [c.u for c in model.coordinates]
    n = len(q)
    size = 6 + n
    M = sp.zeros(size, size)
    f = sp.zeros(size, 1)
    mass = sp.Integer(0)
    first_moment = sp.zeros(3, 1)
    inertia_B = sp.zeros(3, 3)
    kinetic = sp.Integer(0)
    momentum = sp.zeros(3, 1)
    angular_momentum = sp.zeros(3, 1)

    for body in model.bodies:
        r = body.r_B
        r_prime = model.rate(r)
        J = r.jacobian(q) if n else sp.zeros(3, 0)
        V = sp.Matrix.hstack(sp.eye(3), -tilde(r), J)
        a0 = model.rate(r_prime) + 2 * OMEGA.cross(r_prime) + OMEGA.cross(OMEGA.cross(r))

        omega_rel = body.omega_FB_B
        Wq = omega_rel.jacobian(u) if n else sp.zeros(3, 0)
        W = sp.Matrix.hstack(sp.zeros(3, 3), sp.eye(3), Wq)
        omega_body = OMEGA + omega_rel
        alpha0 = model.rate(omega_rel) + OMEGA.cross(omega_rel)
        I_c = body.dcm_FB.T * body.inertia_F * body.dcm_FB  # about the body's center, B components

        m = body.mass
        I_omega = I_c * omega_body
        M += m * V.T * V + W.T * I_c * W
        f += -m * V.T * a0 - W.T * (I_c * alpha0 + omega_body.cross(I_omega))

        mass += m
        first_moment += m * r
        inertia_B += I_c + m * ((r.T * r)[0, 0] * sp.eye(3) - r * r.T)
        v = V_B + r_prime + OMEGA.cross(r)
        omega_F = body.dcm_FB * omega_body  # the rotational part in the body frame: fewer operations
        kinetic += m * (v.T * v)[0, 0] / 2 + (omega_F.T * body.inertia_F * omega_F)[0, 0] / 2
        momentum += m * v
        angular_momentum += m * r.cross(v) + body.dcm_FB.T * (body.inertia_F * omega_F)

    loads = nonconservative_forces(model)
    for i, c in enumerate(model.coordinates):
        f[6 + i] += -sp.diff(model.potential, c.q) + loads[i]

    kane_terms = {
        "M_hh": M[:6, :6],
        "M_qh": M[6:, :6],
        "M_qq": M[6:, 6:],
        "f_h": f[:6, :],
        "f_q": f[6:, :],
    }
    mass_properties = {
        "mass": sp.sympify(mass),
        "firstMoment_B": first_moment,
        "firstMomentPrime_B": model.rate(first_moment),
        "I_B": inertia_B,
        "IPrime_B": model.rate(inertia_B),
    }
    energy_momentum = {
        "kineticEnergy": sp.sympify(kinetic),
        "potentialEnergy": sp.sympify(model.potential),
        "linearMomentum_B": momentum,
        "angularMomentum_B": angular_momentum,
    }
    return Derivation(model, kane_terms, mass_properties, energy_momentum, body_poses(model),
                      load_powers(model, loads))


def nonconservative_forces(model: Model) -> sp.Matrix:
    """The generalized forces of the internal nonconservative loads, one per coordinate. An
    internal torque pair T (on `on`, -T on `against`) does virtual work T . delta(omega_rel): its
    generalized forces are T projected on the partial angular velocities of the relative motion.
    The hub's speeds move both members alike, so their rows get nothing."""
    u = [c.u for c in model.coordinates]
    loads = sp.Matrix([model.nonconservative.get(c.name, sp.Integer(0)) for c in model.coordinates])
    for torque in model.torques:
        omega_rel = torque.on.omega_FB_B
        if torque.against is not None:
            omega_rel = omega_rel - torque.against.omega_FB_B
        if u:
            loads += omega_rel.jacobian(u).T * torque.torque_B
    return loads


def load_powers(model: Model, loads: sp.Matrix) -> dict:
    """The power of the dampers and of the actuators: qDot . Q with the other role's parameters
    zero. Every load vanishes with its role's parameters (Model.check), so the two add up to the
    loads' whole power, and energy balances as dE/dt = damperPower + actuatorPower + the hub's
    external loads' power (the hub's speeds do no work against internal loads)."""
    power = (sp.Matrix([[c.u for c in model.coordinates]]) * loads)[0, 0] if model.coordinates \
        else sp.Integer(0)

    def without(role):
        return {s: 0 for p in model.params if p.role == role for s in sp.Matrix([p.value])}
    return {"damperPower": power.xreplace(without(ACTUATOR)),
            "actuatorPower": power.xreplace(without(DAMPER))}


def _joint_axis(model: Model, body) -> tuple[sp.Matrix, sp.Matrix]:
    """(unit axis, a point on it), B components, of the last rotation that turned the body; zeros
    when none. A point fixed in a body turning by angle phi about the line (a, p) moves as
    dr/dphi = a x (r - p), so the foot of r on the line is p = r + a x dr/dphi. The angle's own
    coordinate is the last one it depends on (a chain's panel i turns by theta_1 + ... + theta_i,
    and theta_i turns panel i alone about hinge i)."""
    if body.joint is None:
        return sp.zeros(3, 1), sp.zeros(3, 1)
    axis, angle = body.joint
    moving = [c for c in model.coordinates if sp.diff(angle, c.q) != 0]
    if not moving:
        return sp.zeros(3, 1), sp.zeros(3, 1)
    q = moving[-1].q
    return axis, body.r_B + axis.cross(sp.diff(body.r_B, q)) / sp.diff(angle, q)


def body_poses(model: Model) -> dict:
    """Every body's pose relative to the hub for drawing it: center of mass r_B, dcm_FB (row-major,
    9 entries), mass and inertia about the center of mass in F (9 entries), and the hinge or spin
    axis that last turned it. One column per body, in declaration order."""
    columns = {"mass": [], "r_B": [], "dcm_FB": [], "I_F": [], "axis_B": [], "axisPoint_B": []}
    for body in model.bodies:
        axis, point = _joint_axis(model, body)
        columns["mass"].append(sp.Matrix([body.mass]))
        columns["r_B"].append(body.r_B)
        columns["dcm_FB"].append(body.dcm_FB.reshape(9, 1))
        columns["I_F"].append(body.inertia_F.reshape(9, 1))
        columns["axis_B"].append(axis)
        columns["axisPoint_B"].append(point)
    return {name: sp.Matrix.hstack(*cols) for name, cols in columns.items()}


def eliminate_scalar_coordinate(kane_terms: dict) -> dict | None:
    """Back-substitution terms for an effector with at most one coordinate, symbolically.

    With one coordinate the only inverse is 1/M_qq, a scalar, so the reduction can join the
    function's CSE and exploit the symmetry of M_hh - M_qh^T M_qh / M_qq (A and D symmetric,
    C = B^T). Larger coordinate blocks are factored numerically instead (returns None).
    """
    M_qh, M_qq = kane_terms["M_qh"], kane_terms["M_qq"]
    n = M_qq.shape[0]
    if n > 1:
        return None
    M = kane_terms["M_hh"]
    f = kane_terms["f_h"]
    if n == 1:
        inverse = 1 / M_qq[0, 0]
        ab = -inverse * M_qh
        c = inverse * kane_terms["f_q"]
        M = M + M_qh.T * ab
        f = f - M_qh.T * c
    else:
        ab, c = sp.zeros(0, 6), sp.zeros(0, 1)
    return {"ab": ab, "c": c, "A": M[:3, :3], "B": M[:3, 3:], "D": M[3:, 3:],
            "vecTrans": f[:3, :], "vecRot": f[3:, :]}
