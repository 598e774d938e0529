"""The model vocabulary's generic parts: families of types from one model file (the panel chain),
frames carried by moving frames, internal torques, and the load-role check."""
import random

import mpmath
import pytest
import sympy as sp

from generator import codegen, kane
from generator.model import ACTUATOR, DAMPER, NONNEGATIVE, POSITIVE, ROTATION, Model
from generator.models import dual_hinged_rigid_body, hinged_rigid_body_chain


def _values(derivation, rng):
    """Random exact rationals for every symbol of a derivation (rotation parameters get an exactly
    orthonormal rotation, from a rational quaternion), so that only the trigonometry is rounded."""
    def rational(lo, hi):
        return sp.Rational(rng.randint(int(lo * 1000), int(hi * 1000)), 1000)

    model = derivation.model
    values = {}
    for p in model.params:
        if p.rule == ROTATION:
            w, x, y, z = (rational(-1, 1) for _ in range(4))
            n = w * w + x * x + y * y + z * z
            R = sp.Matrix([[w * w + x * x - y * y - z * z, 2 * (x * y + w * z), 2 * (x * z - w * y)],
                           [2 * (x * y - w * z), w * w - x * x + y * y - z * z, 2 * (y * z + w * x)],
                           [2 * (x * z + w * y), 2 * (y * z - w * x), w * w - x * x - y * y + z * z]]) / n
            values.update({p.value[i, j]: R[i, j] for i in range(3) for j in range(3)})
        else:
            for s in sp.Matrix([p.value]):
                values.setdefault(s, rational(0.5, 2.0))
    for c in model.coordinates:
        values[c.q], values[c.u] = rational(-1, 1), rational(-1, 1)
    for s in list(kane.OMEGA) + list(kane.V_B):
        values[s] = rational(-0.5, 0.5)
    return values


def _evaluator(derivation, names):
    """The Kane terms `names` of a derivation as one function of a {symbol: rational} dict, in
    30-digit arithmetic (lambdified once: substituting into the large unsimplified expressions is
    far slower)."""
    entries = [e for name in names for e in derivation.kane_terms[name]]
    symbols = sorted(set().union(*(e.free_symbols for e in entries)), key=lambda s: s.name)
    f = sp.lambdify(symbols, entries, modules="mpmath")

    def evaluate(values):
        mpmath.mp.dps = 30
        return f(*[mpmath.mpf(values[s].p) / values[s].q for s in symbols])
    return evaluate


def test_chain_of_two_is_the_dual_hinged_rigid_body():
    """chain(2) declares the same parameters and coordinates as dual_hinged_rigid_body (one built
    in a loop with summed angles, the other written out with a chained rotation): their equations
    must agree."""
    chain, dual = hinged_rigid_body_chain.chain(2), dual_hinged_rigid_body.build()
    assert [(p.name, p.rule, p.role) for p in chain.params] == [(p.name, p.rule, p.role) for p in dual.params]
    assert [c.name for c in chain.coordinates] == [c.name for c in dual.coordinates]
    names = ("M_hh", "M_qh", "M_qq", "f_h", "f_q")
    a, b = kane.derive(chain), kane.derive(dual)
    ours, theirs = _evaluator(a, names), _evaluator(b, names)
    rng = random.Random(7)
    for _ in range(2):
        values = _values(a, rng)
        x, y = ours(values), theirs(values)
        scale = max(1, max(abs(v) for v in y))
        assert max(abs(u - v) for u, v in zip(x, y)) < 1e-20 * scale


def test_a_model_file_may_build_a_family_of_types():
    models = [m for source, m in codegen.load_models() if source.endswith("hinged_rigid_body_chain.py")]
    assert [m.type_name for m in models] == [f"hinged_rigid_body_chain_{n}"
                                             for n in hinged_rigid_body_chain.LENGTHS]
    for n, m in zip(hinged_rigid_body_chain.LENGTHS, models):
        assert len(m.coordinates) == n and len(m.bodies) == n
        assert f"l{n}" not in [p.name for p in m.params]  # the last panel has no further hinge


def test_fixed_frame_turns_with_its_parent():
    m = Model("t", "ts", "test")
    a = m.coordinate("a")
    b = m.coordinate("b")
    dcm = m.matrix3("dcm_CF", ROTATION)
    F = m.hub_frame().rotated(3, a.q)
    C = F.fixed(dcm)
    assert C.omega_FB_B == F.omega_FB_B
    assert C.dcm_FB == dcm * F.dcm_FB
    D = C.rotated(3, b.q)
    assert sp.simplify(D.omega_FB_B - (a.u * F.axis_B(3) + b.u * C.axis_B(3))) == sp.zeros(3, 1)
    assert F.to_B(sp.Matrix([1, 0, 0])) == F.axis_B(1)


def _two_bodies(with_torques):
    m = Model("t", "ts", "test")
    tau = m.scalar("tau", doc="", role=ACTUATOR)
    a = m.coordinate("a")
    b = m.coordinate("b")
    S1 = m.hub_frame().rotated(3, a.q)
    S2 = S1.rotated(1, b.q)
    m.rigid_body("one", sp.Integer(1), sp.eye(3), S1, sp.zeros(3, 1))
    m.rigid_body("two", sp.Integer(1), sp.eye(3), S2, sp.Matrix([1, 0, 0]))
    if with_torques:
        # About S2's axis 1 between the bodies: works on b only (S2 turns about it relative to S1).
        m.add_torque(tau * S2.axis_B(1), on=S2, against=S1)
        # About b3 on S2 against the hub: works on a (S1 turns about b3), not on b (s1_1 is
        # perpendicular to b3).
        m.add_torque(tau * sp.Matrix([0, 0, 1]), on=S2)
        m.check()
    return m


def test_torque_becomes_generalized_forces_through_relative_partial_angular_velocities():
    Q = kane.derive(_two_bodies(True)).kane_terms["f_q"] - kane.derive(_two_bodies(False)).kane_terms["f_q"]
    tau = sp.Symbol("p_tau")
    assert sp.simplify(Q - sp.Matrix([tau, tau])) == sp.zeros(2, 1)
    hub_rows = kane.derive(_two_bodies(True)).kane_terms["f_h"] - kane.derive(_two_bodies(False)).kane_terms["f_h"]
    assert sp.simplify(hub_rows) == sp.zeros(6, 1)  # an internal pair: nothing on the hub's rows


def test_load_that_does_not_vanish_with_its_roles_off_is_rejected():
    m = Model("t", "ts", "test")
    mass = m.scalar("mass", POSITIVE)
    l = m.scalar("l", POSITIVE)
    c = m.scalar("c", NONNEGATIVE, "", DAMPER)
    q = m.coordinate("q")
    L = m.hub_frame().rotated(1, q.q)
    m.particle("p", mass, -l * L.axis_B(3))
    m.add_torque(-c * l**2 * L.omega_FB_B, on=L)  # a moment arm without a role is fine
    m.check()
    m.add_generalized_force(q, -l * q.u)  # a damper whose coefficient has no role is not
    with pytest.raises(ValueError, match="does not vanish"):
        m.check()
