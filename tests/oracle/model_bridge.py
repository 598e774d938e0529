"""Generic bridge: a generator Model declaration -> sympy.physics.mechanics objects -> Kane's method.

What is taken from the model file (the model author's *declarations*, SPEC-level facts):
  parameters (name, shape, rule), coordinates, and per body: mass, r_B (center of mass from B, B
  components), dcm_FB (body frame, with the chain of constant and elementary-rotation factors it
  was built from), inertia_F (about the center of mass, F components); the potential energy, the
  nonconservative generalized forces, and each internal torque (B components) with the frames it
  acts on.
What is NOT taken from it, but derived here independently by sympy.physics.mechanics:
  every velocity (time derivative of the position in N), every angular velocity (derived from
  the orientation set with orient_explicit, link by link along the chain of factors, from each
  link's dcm's time derivative, and composed by SymPy; the model's omega_FB_B, which the
  generator's engine uses, is deliberately ignored so that it is checked), partial velocities,
  accelerations, Kane's mass matrix and forcing, kinetic energy and angular momentum.
Nothing of the generator's engine (generator/kane.py, codegen.py, generated/) is imported: the
model files are loaded through a bare `generator` package object, so generator/__init__.py (which
imports the engine) never runs; load_models() asserts it.

Conventions (docs/conventions.md, as in kane_model.py):
- q: r_BN_N (3), MRP sigma_BN (3), then every effector's coordinates; N->B orientation from the
  quaternion that corresponds to the MRP.
- u: v_BN_N (N components), omega_BN_B (B components), then every coordinate's rate, in the
  order the effectors are given (the test gives them in the registry's type-major order).
- Kane's M u' = f therefore has u' = [rDDot_BN_N; omegaDot_BN_B; qDDot].

Internal loads.  The model states them as generalized forces on its own coordinates: Q = -dV/dq
+ Q_nc.  They are added to Kane's forcing rows of those coordinates' speeds (f_r += Q_r) and to no
other row, because
  (1) an internal load is an action-reaction pair between the hub and the effector (or between
      bodies of the effector); its virtual work depends only on the relative motion, i.e. on the
      effector's coordinates: delta W = sum_r Q_r delta q_r.  The hub speeds' partial velocities
      are the same rigid motion of B for both members of each pair, so their contributions cancel
      (for a force pair this needs the reaction on the line of action: a moment-free pair);
  (2) for the effector speeds u_r = qDot_r (our kinematic equations), the partial derivative of
      qDot with respect to u_r is the unit vector e_r, so Kane's generalized active force is Q_r.
  The potential and forces are asserted to depend only on the effector's own coordinates, rates
  and parameters, which is what (1) needs.  The sign convention of KanesMethod.forcing (forcing
  = Fr + ..., so a generalized active force adds with a plus sign) is checked numerically in
  check_sympy_conventions().
Internal torque pairs (the model's add_torque: a torque on the bodies moving with one frame and
its reaction on another frame, or the hub) are not projected by the model: they go to KanesMethod
as loads on those two frames (built as the bodies' frames are), so the generalized forces come
from SymPy's own partial angular velocities.

Diagnostics: per body, SymPy's kinetic_energy and angular_momentum about the inertial origin O
(N components), mass, position and velocity; the system quantities are summed numerically, with
the textbook split H_O = r_CO x m v_C + H_C (exact: sum m rho_i = 0 and sum m rho_i' = 0 about C)
and T = 1/2 m v_C.v_C + T_C.  (Taking angular_momentum about a symbolic C directly gives the same
numbers but costs ten times more to lambdify.)

Symbolic once, numeric many times: everything is lambdified to mpmath (40 digits) with one joint
CSE, so the oracle's own round-off is negligible.  Parameters of rotation type are orthonormal only
to double round-off (they come from JSON doubles), and SymPy's angular velocity from a dcm and its
inertia transformations assume orthonormality, so the oracle's own error is about 1e-16 relative,
still far below the 1e-12 tolerance.
"""

import sys
import time
import types
from pathlib import Path

import mpmath
import numpy as np
import sympy as sp
from sympy.core.function import AppliedUndef
from sympy.physics.mechanics import (KanesMethod, Particle, Point, ReferenceFrame, RigidBody,
                                     dynamicsymbols)
from sympy_hub import Hub, vec
from sympy.physics.vector import Dyadic, Vector, express
import sympy.physics.mechanics.kane as _kane_module

from oracle_common import nonzero, random_inertia, random_rotation, random_unit, to_list

mpmath.mp.dps = 40


def _fast_msubs(msubs):
    """KanesMethod (SymPy 1.11) substitutes with msubs, which rebuilds and re-evaluates every node
    of the expression tree, even where nothing is substituted (it does so with an empty dict for
    the auxiliary speeds on every partial velocity, acceleration and inertia term): most of the
    derivation time for the larger effectors. KanesMethod's dicts map derivatives (q' -> u,
    q'' -> u', u' -> 0, auxiliary speeds) to expressions; xreplace makes the same replacements,
    rebuilding only what changes. (msubs leaves the inside of a Derivative alone; no key here is
    a part of a Derivative other than itself: they are whole first or second time derivatives.)
    The comparisons against the runtime check the result in any case."""
    def wrapped(expr, *sub_dicts, smart=False, **kwargs):
        if smart or kwargs:
            return msubs(expr, *sub_dicts, smart=smart, **kwargs)
        merged = {}
        for d in sub_dicts:
            merged.update(d)
        if not merged:
            return expr
        if isinstance(expr, (sp.MatrixBase, Vector, Dyadic)):
            return expr.applyfunc(lambda x: sp.sympify(x).xreplace(merged))
        return sp.sympify(expr).xreplace(merged)
    wrapped.fast_msubs = True
    wrapped.__wrapped__ = msubs
    return wrapped


if not getattr(_kane_module.msubs, "fast_msubs", False):
    _kane_module.msubs = _fast_msubs(_kane_module.msubs)

REPO = Path(__file__).resolve().parents[2]

# ------------------------------------------------------------------ model files
def _bare_generator_package(repo=REPO):
    """Make `import generator.model` / `generator.models.X` work without running
    generator/__init__.py (which imports the engine)."""
    gen_dir = str(Path(repo) / "generator")
    existing = sys.modules.get("generator")
    if existing is not None:
        if getattr(existing, "__path__", None) != [gen_dir] or hasattr(existing, "generate"):
            raise RuntimeError(f"a different `generator` package is already imported: {existing}")
        return
    pkg = types.ModuleType("generator")
    pkg.__path__ = [gen_dir]
    pkg.__doc__ = "bare package for the oracle: model declarations only"
    sys.modules["generator"] = pkg


def load_models(repo=REPO):
    """{type_name: build function} for every model file under generator/models, hub included
    (found as the generator finds them, by generator.models.declared)."""
    _bare_generator_package(repo)
    from generator.models import declared
    builders = {}
    for _, model in declared():
        if model.type_name in builders:
            raise RuntimeError(f"two model declarations name type {model.type_name}")
        # Nothing here changes a Model (systems substitute into copies of its expressions).
        builders[model.type_name] = lambda model=model: model
    engine = [m for m in ("generator.kane", "generator.codegen", "generator.printer")
              if m in sys.modules]
    assert not engine, f"the oracle must not load the generator's engine: {engine}"
    return builders


# ------------------------------------------------------------------ random valid values
# Plausible magnitudes (a hub of 500-1000 kg with appendages of 5-100 kg) so that the mass matrix
# is well conditioned (the test asserts cond(M) * 1e-15 < 1e-12).
EFFECTOR_RANGES = {
    "mass": (5.0, 100.0),        # kg: a kPositive scalar that is some body's mass
    "inertia": (10.0, 100.0),    # kg m^2: principal moments of a kInertia matrix
    "positive": (0.5, 2.0),      # other kPositive scalars (lengths, m)
    "nonnegative": (1.0, 100.0),  # springs, dampers
    "any_scalar": (0.5, 10.0),   # kAny scalars (motor torques, forces): nonzero, either sign
    "any_component": 1.5,        # kAny vector / matrix components (positions, m)
}
HUB_RANGES = dict(EFFECTOR_RANGES, mass=(500.0, 1000.0), inertia=(200.0, 1000.0),
                  any_component=0.4)


def mass_param_names(model):
    """Names of the parameters that appear in some body's mass (known from the bodies, not the
    names)."""
    syms = set()
    for b in model.bodies:
        syms |= sp.sympify(b.mass).free_symbols
    return {p.name for p in model.params if p.shape == "scalar" and p.value in syms}


def random_param_value(rng, param, is_mass, ranges):
    shape, rule = param.shape, param.rule
    if shape == "scalar":
        if rule == "kPositive":
            return float(rng.uniform(*ranges["mass" if is_mass else "positive"]))
        if rule == "kNonNegative":
            return float(rng.uniform(*ranges["mass" if is_mass else "nonnegative"]))
        if rule == "kAny":
            return nonzero(rng, *ranges["any_scalar"])
    elif shape == "vector3":
        if rule == "kUnitVector":
            return to_list(random_unit(rng))
        if rule == "kAny":
            h = ranges["any_component"]
            return to_list(rng.uniform(-h, h, size=3))
    elif shape == "matrix3":
        if rule == "kRotation":
            return to_list(random_rotation(rng))
        if rule == "kInertia":
            return to_list(random_inertia(rng, *ranges["inertia"]))
        if rule == "kAny":
            h = ranges["any_component"]
            return to_list(rng.uniform(-h, h, size=(3, 3)))
    raise NotImplementedError(f"no random value for a {shape} parameter with rule {rule} "
                              f"({param.name}): extend random_param_value")


def random_params(rng, model, ranges=EFFECTOR_RANGES):
    masses = mass_param_names(model)
    return {p.name: random_param_value(rng, p, p.name in masses, ranges) for p in model.params}


def random_coordinates(rng, model):
    """Coordinates and rates, field names as the scenario files spell them (name, name_dot)."""
    out = {}
    for c in model.coordinates:
        out[c.name] = nonzero(rng, 0.05, 0.6)
        out[c.name + "_dot"] = nonzero(rng, 0.02, 0.3)
    return out


def check_param_value(param, value, tol=1e-12):
    """Raises AssertionError unless value satisfies param's rule (docs/scenario-format.md)."""
    v = np.asarray(value, dtype=float)
    expect = {"scalar": (), "vector3": (3,), "matrix3": (3, 3)}[param.shape]
    assert v.shape == expect, (param.name, v.shape)
    assert np.all(np.isfinite(v)), param.name
    rule = param.rule
    if rule == "kPositive":
        assert v > 0, param.name
    elif rule == "kNonNegative":
        assert v >= 0, param.name
    elif rule == "kUnitVector":
        assert abs(np.linalg.norm(v) - 1) < tol, param.name
    elif rule == "kRotation":
        assert np.allclose(v @ v.T, np.eye(3), rtol=0, atol=tol), param.name
        assert abs(np.linalg.det(v) - 1) < tol, param.name
    elif rule == "kInertia":
        assert np.array_equal(v, v.T), param.name
        p = np.linalg.eigvalsh(v)
        assert p.min() > 0 and p[0] + p[1] > p[2], param.name
    else:
        assert rule == "kAny", f"{param.name}: unknown rule {rule}"


# ------------------------------------------------------------------ the symbolic system
class _Frame(ReferenceFrame):
    """A ReferenceFrame whose orient_explicit derives the angular velocity from the dcm's time
    derivative exactly as SymPy's does (w~ = C' C^T, C = parent.dcm(child)), but without SymPy's
    expand + trigsimp of each component: on a product of several rotations with symbolic mounting
    matrices (a panel of a chain, a wheel in a gimbal) that simplification takes minutes, and the
    numbers are the same (to the orthonormality of the rotation parameters, as before)."""

    def _w_diff_dcm(self, otherframe):
        dcm = otherframe.dcm(self)
        w = dcm.diff(dynamicsymbols._t) * dcm.T
        return Vector([(sp.Matrix([w[2, 1], w[0, 2], w[1, 0]]), otherframe)])




def _dyadic(frame, I):
    axes = (frame.x, frame.y, frame.z)
    return sum((I[i, j] * (axes[i] | axes[j]) for i in range(3) for j in range(3)
                if I[i, j] != 0), 0 * (frame.x | frame.x))


def _ncomp(v, N):
    v = express(v, N)
    return sp.Matrix([v.dot(e) for e in (N.x, N.y, N.z)])


def _param_entries(p):
    """[(index tuple, symbol)] of a parameter's entries (symmetric matrices repeat symbols)."""
    if p.shape == "scalar":
        return [((), p.value)]
    if p.shape == "vector3":
        return [((i,), p.value[i]) for i in range(3)]
    return [((i, j), p.value[i, j]) for i in range(3) for j in range(3)]


def _entry_value(value, idx):
    for i in idx:
        value = value[i]
    return value


def omega_discrepancies(model, rng):
    """{body name: max |omega_FB_B(model) - omega_FB_B(SymPy)|} at random parameters, coordinates
    and rates, where SymPy's is derived from the time derivative of the model's dcm_FB.  A model
    whose stated angular velocity disagrees with its own orientation is caught here with the
    body's name (the system comparison would catch it too, less specifically)."""
    t = dynamicsymbols._t
    B = ReferenceFrame("B")
    qd = {c.q: dynamicsymbols(f"q_{c.name}") for c in model.coordinates}
    back = {v: k for k, v in qd.items()}
    qdot_u = {qd[c.q].diff(t): c.u for c in model.coordinates}
    params = random_params(rng, model)
    coords = random_coordinates(rng, model)
    num = {}
    for p in model.params:
        for idx, sym in _param_entries(p):
            num[sym] = _entry_value(params[p.name], idx)
    for c in model.coordinates:
        num[c.q], num[c.u] = coords[c.name], coords[c.name + "_dot"]
    out = {}
    for body in model.bodies:
        F = _Frame("F")
        F.orient_explicit(B, sp.Matrix(body.dcm_FB).xreplace(qd).T)
        w = F.ang_vel_in(B).to_matrix(B).subs(qdot_u).xreplace(back)
        d = (w - sp.Matrix(body.omega_FB_B)).xreplace(num).evalf(30)
        out[body.name] = max(abs(float(x)) for x in d)
    return out


class _Instance:
    """One effector (or the hub) in the system: fresh model, renamed symbols, value getters."""

    def __init__(self, model, key, path, t_speeds):
        self.model, self.key, self.path = model, key, path  # path: ("hub",) or (list_name, index)
        self.rename = {}
        self.getters = []  # (new symbol, param name, index tuple)
        for p in model.params:
            for idx, sym in _param_entries(p):
                if sym in self.rename:  # symmetric matrices share the symbol of (i, j), (j, i)
                    continue
                new = sp.Symbol(f"{key}__{sym.name}")
                self.rename[sym] = new
                self.getters.append((new, p.name, idx))
        self.q = [dynamicsymbols(f"{key}__q_{c.name}") for c in model.coordinates]
        self.u = list(t_speeds)
        self.q_plain = {c.q: qd for c, qd in zip(model.coordinates, self.q)}
        self.u_plain = {c.u: ud for c, ud in zip(model.coordinates, self.u)}

    def sub(self, expr):
        """Model expression -> system expression (coordinates as functions of time)."""
        rep = dict(self.rename)
        rep.update(self.q_plain)
        rep.update(self.u_plain)
        if isinstance(expr, sp.MatrixBase):
            return sp.Matrix(expr).xreplace(rep)
        return sp.sympify(expr).xreplace(rep)

    def entry(self, desc):
        d = desc[self.path[0]]
        return d if len(self.path) == 1 else d[self.path[1]]

    def values(self, desc):
        e = self.entry(desc)
        return [_entry_value(e[name], idx) for _, name, idx in self.getters]


class KaneSystem:
    """Hub (from the hub model) plus the given effectors, derived with KanesMethod.

    effectors: list of (model builder, list_name) in generalized-speed order; instances of the
    same list are numbered in order of appearance (their index in the description's list).
    """

    def __init__(self, hub_builder, effectors):
        t0 = time.perf_counter()
        t = dynamicsymbols._t
        hub_model = hub_builder()
        assert hub_model.is_hub and not hub_model.coordinates

        # ---- instances and their coordinates / speeds
        models = [b() for b, _ in effectors]
        n_coord = sum(len(m.coordinates) for m in models)
        r = list(dynamicsymbols("x y z"))
        s = list(dynamicsymbols("s1:4"))
        u = list(dynamicsymbols(f"u1:{7 + n_coord}"))
        uv, uw = u[0:3], u[3:6]
        self.hub = _Instance(hub_model, "hub", ("hub",), [])
        self.instances = []
        counts, k = {}, 6
        for model, (_, list_name) in zip(models, effectors):
            assert model.list_name == list_name and not model.is_hub
            index = counts.get(list_name, 0)
            counts[list_name] = index + 1
            n = len(model.coordinates)
            inst = _Instance(model, f"e{len(self.instances)}", (list_name, index), u[k:k + n])
            k += n
            self.instances.append(inst)
        q_eff = [qq for inst in self.instances for qq in inst.q]
        q = r + s + q_eff
        self.q, self.u = q, u

        # ---- parameters: the hub's, the external loads, every instance's
        F_B = sp.Matrix(sp.symbols("F_B_0:3"))
        L_B = sp.Matrix(sp.symbols("L_B_0:3"))
        self.load_syms = list(F_B) + list(L_B)

        # ---- hub frame and points
        hub_frames = Hub(r, s, uv, uw)
        N, B, O, Bp = hub_frames.N, hub_frames.B, hub_frames.O, hub_frames.point
        self.N, self.B, self.O = N, B, O

        # qDot -> u for everything but the attitude (positions and orientations relative to B
        # never involve sigma: their N derivatives use B's angular velocity u4..u6 instead)
        qdot_u = {r[i].diff(t): uv[i] for i in range(3)}
        for inst in self.instances:
            qdot_u.update({qq.diff(t): uu for qq, uu in zip(inst.q, inst.u)})
        self.qdot_u = qdot_u

        # ---- bodies
        self._frames = {}  # (instance, frame-chain prefix) -> ReferenceFrame, shared
        bodies = []
        self.body_info = []  # (instance key, body name, sympy body)
        for inst in [self.hub] + self.instances:
            for body in inst.model.bodies:
                bodies.append(self._body(inst, body, N, B, O, Bp))
                self.body_info.append((inst.key, body.name, bodies[-1]))
        loads = [(Bp, vec(B, F_B)), (B, vec(B, L_B))]

        # ---- internal torque pairs (add_torque): applied as what they are, a torque on the frame
        # `on` and its reaction on `against` (the hub by default), with SymPy deriving those
        # frames' angular velocities from their orientation; the model's omega is not used.
        for inst in self.instances:
            own = set(inst.q) | set(inst.u) | set(inst.rename.values())
            for i, torque in enumerate(inst.model.torques):
                T = inst.sub(torque.torque_B)
                self._assert_own(T, own, f"{inst.model.type_name} torque {i}")
                on = self._frame(inst, torque.on.factors, torque.on.dcm_FB,
                                 f"{inst.key}_torque{i}_on", B)
                against = B if torque.against is None else self._frame(
                    inst, torque.against.factors, torque.against.dcm_FB,
                    f"{inst.key}_torque{i}_against", B)
                loads += [(on, vec(B, T)), (against, -vec(B, T))]

        # ---- internal loads as generalized forces on each instance's own coordinates
        Q = sp.zeros(len(u), 1)
        potential = sp.S.Zero
        for inst in self.instances:
            own = set(inst.q) | set(inst.u) | set(inst.rename.values())
            V = inst.sub(inst.model.potential)
            potential += V
            self._assert_own(V, own, f"{inst.model.type_name} potential")
            for c, qq, uu in zip(inst.model.coordinates, inst.q, inst.u):
                Qc = -sp.diff(V, qq) + inst.sub(inst.model.nonconservative.get(c.name, 0))
                self._assert_own(Qc, own, f"{inst.model.type_name} load on {c.name}")
                Q[u.index(uu)] += Qc
            unknown = set(inst.model.nonconservative) - {c.name for c in inst.model.coordinates}
            assert not unknown, f"nonconservative force on an unknown coordinate: {unknown}"

        # ---- kinematic differential equations (MRP kinematics for the attitude)
        kd = hub_frames.kinematic_equations()
        kd += [qq.diff(t) - uu for inst in self.instances for qq, uu in zip(inst.q, inst.u)]

        kane = KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=kd)
        kane.kanes_equations(bodies, loads)
        self.derive_seconds = time.perf_counter() - t0
        M = kane.mass_matrix
        f = kane.forcing + Q
        self.kane, self.bodies, self.Q = kane, bodies, Q

        # ---- per-body energy and momentum (N components), summed numerically in evaluate()
        outputs = {"M": M, "f": f, "V": sp.Matrix([potential]), "dcm_BN": B.dcm(N)}
        for key, name, b in self.body_info:
            cm = b.point if isinstance(b, Particle) else b.masscenter
            tag = f"{key}.{name}"
            outputs[tag + ".T"] = sp.Matrix([b.kinetic_energy(N)])
            outputs[tag + ".H_O"] = _ncomp(b.angular_momentum(O, N), N)
            outputs[tag + ".m"] = sp.Matrix([b.mass])
            outputs[tag + ".r"] = _ncomp(cm.pos_from(O), N)
            outputs[tag + ".v"] = _ncomp(cm.vel(N), N)

        # ---- replace q(t), u(t) by plain symbols; one joint CSE; lambdify to mpmath
        qs = sp.symbols(f"q_0:{len(q)}")
        us = sp.symbols(f"u_0:{len(u)}")
        rep = dict(zip(q, qs))
        rep.update(dict(zip(u, us)))
        self.params = [g for inst in [self.hub] + self.instances for g in inst.getters]
        self.args = list(qs) + list(us) + self.load_syms + [p for p, _, _ in self.params]
        argset = set(self.args)
        flat, self._layout = [], []
        for name, expr in outputs.items():
            e = sp.Matrix(expr).xreplace(rep)
            leftover = e.atoms(AppliedUndef) | e.atoms(sp.Derivative)
            assert not leftover, f"{name}: dynamic symbols left: {leftover}"
            assert not (e.free_symbols - argset), (name, e.free_symbols - argset)
            self._layout.append((name, e.shape, len(flat)))
            flat.extend(e)
        self.n_outputs = len(flat)
        # The joint CSE first, then lambdify of the reduced expressions with those replacements:
        # lambdify writes str() of whatever it is given into the function's docstring, which for
        # the unreduced outputs of a large system takes longer than everything else here.
        replacements, reduced = sp.cse(flat, order="none")
        self.ops = sum(sp.count_ops(e) for _, e in replacements) + sum(sp.count_ops(e) for e in reduced)
        self._func = sp.lambdify(self.args, reduced, modules="mpmath",
                                 cse=lambda exprs: (replacements, exprs))
        self.setup_seconds = time.perf_counter() - t0

    @staticmethod
    def _assert_own(expr, own, what):
        stray = {a for a in sp.sympify(expr).atoms(sp.Symbol, AppliedUndef) if a not in own
                 and a != dynamicsymbols._t}
        assert not stray, f"{what} depends on something not its own: {stray}"

    def _frame(self, inst, factors, dcm_FB, name, B):
        """The frame of a model's dcm_FB (B itself for the identity), built as the model built it:
        a chain of frames, one link per factor (a constant mounting dcm or one elementary
        rotation; dcm_FB = factors[-1] * ... * factors[0]), shared by the bodies and torques of an
        effector that share a prefix. Each link is oriented with orient_explicit, which derives its
        angular velocity from the time derivative of the link's dcm (_Frame: SymPy's formula,
        without SymPy's simplification of the result), and SymPy composes them along the chain.
        (Orienting by the whole product would do the same, but SymPy's simplification of a
        product of several rotations with symbolic mounting matrices takes minutes.)"""
        factors = list(factors) or ([dcm_FB] if sp.Matrix(dcm_FB) != sp.eye(3) else [])
        product = sp.eye(3)
        for f in factors:
            product = sp.Matrix(f) * product
        assert product == sp.Matrix(dcm_FB), f"{name}: the frame's factors do not multiply to its dcm_FB"
        F = B
        for i in range(len(factors)):
            key = (inst.key, tuple(id(f) for f in factors[:i + 1]))
            if key not in self._frames:
                link = _Frame(f"{name}_{i}")
                # orient_explicit(parent, M) sets parent.dcm(child) = M, i.e. link.dcm(F) = M^T; we
                # want link.dcm(F) = the factor (rows: the link's unit vectors in F components).
                # SymPy derives the link's angular velocity from the dcm's time derivative
                # (checked in check_sympy_conventions); the speeds then replace the rates.
                link.orient_explicit(F, inst.sub(factors[i]).T)
                link.set_ang_vel(F, link.ang_vel_in(F).subs(self.qdot_u))
                self._frames[key] = link
            F = self._frames[key]
        return F

    def _body(self, inst, body, N, B, O, Bp):
        name = f"{inst.key}.{body.name}"
        F = self._frame(inst, body.factors, body.dcm_FB, name.replace(".", "_"), B)
        P = Point(name)
        P.set_pos(Bp, vec(B, inst.sub(body.r_B)))
        # Velocity: the time derivative of the position from the inertial origin, in N (SymPy
        # uses B's angular velocity u4..u6 for the B components), with qDot -> u, set explicitly.
        P.set_vel(N, P.pos_from(O).dt(N).subs(self.qdot_u))
        mass = inst.sub(body.mass)
        I = inst.sub(body.inertia_F)
        if I.is_zero_matrix:
            return Particle(name, P, mass)
        return RigidBody(name, P, F, mass, (_dyadic(F, I), P))

    # ------------------------------------------------------------------ numeric evaluation
    def arg_values(self, desc):
        hub = desc["hub"]
        qv = list(hub["r_BN_N"]) + list(hub["sigma_BN"])
        uv = list(hub["v_BN_N"]) + list(hub["omega_BN_B"])
        for inst in self.instances:
            e = inst.entry(desc)
            qv += [e[c.name] for c in inst.model.coordinates]
            uv += [e[c.name + "_dot"] for c in inst.model.coordinates]
        ext = desc.get("external", {"force_B": [0, 0, 0], "torque_B": [0, 0, 0]})
        loads = list(ext["force_B"]) + list(ext["torque_B"])
        vals = qv + uv + loads + [v for inst in [self.hub] + self.instances
                                  for v in inst.values(desc)]
        return [mpmath.mpf(v) for v in vals]

    def evaluate(self, desc):
        """Dict name -> mpmath matrix: M, f, dcm_BN and the diagnostics of docs/conventions.md."""
        flat = self._func(*self.arg_values(desc))
        raw = {}
        for name, (rows, cols), start in self._layout:
            raw[name] = mpmath.matrix(rows, cols)
            for i in range(rows):
                for j in range(cols):
                    raw[name][i, j] = flat[start + i * cols + j]
        out = {"M": raw["M"], "f": raw["f"], "dcm_BN": raw["dcm_BN"]}
        T, m = mpmath.mpf(0), mpmath.mpf(0)
        H, mr, mv = mpmath.matrix(3, 1), mpmath.matrix(3, 1), mpmath.matrix(3, 1)
        for key, name, _ in self.body_info:
            tag = f"{key}.{name}"
            mi = raw[tag + ".m"][0, 0]
            T += raw[tag + ".T"][0, 0]
            H += raw[tag + ".H_O"]
            m += mi
            mr += mi * raw[tag + ".r"]
            mv += mi * raw[tag + ".v"]
        V = raw["V"][0, 0]
        r_C, v_C = mr / m, mv / m
        T_orb = m * (v_C.T * v_C)[0, 0] / 2
        H_orb = _cross(r_C, m * v_C)
        out.update({
            "T": mpmath.matrix([[T + V]]),
            "H_N": H,
            "Trot": mpmath.matrix([[T - T_orb + V]]),
            "Hrot_N": H - H_orb,
            "Torb": mpmath.matrix([[T_orb]]),
            "Horb_N": H_orb,
            "mass": mpmath.matrix([[m]]),
            "r_CN_N": r_C,
        })
        return out


def _cross(a, b):
    return mpmath.matrix([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                          a[0] * b[1] - a[1] * b[0]])


# ------------------------------------------------------------------ SymPy conventions used above
def check_sympy_conventions():
    """Numerically confirm the SymPy 1.11 behaviour this bridge relies on."""
    t = dynamicsymbols._t
    a, b = dynamicsymbols("a b")
    vals = {a: 0.3, b: -0.7, a.diff(t): 0.11, b.diff(t): 0.37}
    N = ReferenceFrame("N")
    A = ReferenceFrame("A")
    C = ReferenceFrame("C")
    A.orient_axis(N, N.y, a)
    C.orient_axis(A, A.z, b)
    # orient_explicit(parent, M): child.dcm(parent) == M^T, and SymPy derives the angular velocity
    # from the dcm's time derivative: same as for the chained axis rotations.
    # (SymPy's ReferenceFrame and _Frame, its form without the simplification, which the system's
    # frame links and omega_discrepancies use.) A chain of two orient_explicit links composes like
    # the chained axis rotations too.
    w_axis = _ncomp(C.ang_vel_in(N), N).subs(vals)
    assert sum(float(x) ** 2 for x in w_axis) > 0.1  # not trivially zero
    for kind in (ReferenceFrame, _Frame):
        E = kind("E")
        E.orient_explicit(N, C.dcm(N).T)
        assert sp.simplify(E.dcm(N) - C.dcm(N)) == sp.zeros(3, 3)
        w_dcm = _ncomp(E.ang_vel_in(N), N).subs(vals)
        assert max(abs(float(x)) for x in (w_axis - w_dcm)) < 1e-14, (kind, w_axis, w_dcm)
    L1, L2 = _Frame("L1"), _Frame("L2")
    L1.orient_explicit(N, A.dcm(N).T)
    L2.orient_explicit(L1, C.dcm(A).T)
    w_chain = _ncomp(L2.ang_vel_in(N), N).subs(vals)
    assert max(abs(float(x)) for x in (w_axis - w_chain)) < 1e-14, (w_axis, w_chain)
    # dcm rows are the child's unit vectors in the parent's components
    assert sp.simplify(express(E.x, N).dot(N.z) - E.dcm(N)[0, 2]) == 0
    # KanesMethod.forcing = Fr + (nonlinear part of Fr*): a 1-DOF particle with force -k x along
    # n1 has forcing -k x, so a generalized active force adds to forcing with a plus sign.
    x, v = dynamicsymbols("x v")
    k, m = sp.symbols("k m")
    O = Point("O")
    O.set_vel(N, 0)
    P = Point("P")
    P.set_pos(O, x * N.x)
    P.set_vel(N, v * N.x)
    kane = KanesMethod(N, q_ind=[x], u_ind=[v], kd_eqs=[x.diff(t) - v])
    kane.kanes_equations([Particle("p", P, m)], [(P, -k * x * N.x)])
    assert sp.simplify(kane.forcing[0] + k * x) == 0 and sp.simplify(kane.mass_matrix[0] - m) == 0
    # The xreplace-based msubs that KanesMethod uses here (_fast_msubs) gives SymPy's own result:
    # a rigid body on a rotating arm, with a torque that depends on the speeds, derived both ways.
    fast = _kane_module.msubs
    try:
        results = []
        for substitute in (fast, getattr(fast, "__wrapped__", None)):
            assert substitute is not None, "_fast_msubs keeps the original msubs as __wrapped__"
            _kane_module.msubs = substitute
            q1, q2, u1, u2 = dynamicsymbols("q1 q2 u1 u2")
            R = ReferenceFrame("R")
            S = ReferenceFrame("S")
            R.orient_axis(N, N.z, q1)
            R.set_ang_vel(N, u1 * N.z)
            S.orient_axis(R, R.x, q2)
            S.set_ang_vel(R, u2 * R.x)
            Q = Point("Q")
            Q.set_pos(O, 2 * R.x + q2 * R.y)
            Q.set_vel(N, Q.pos_from(O).dt(N).subs({q1.diff(t): u1, q2.diff(t): u2}))
            body = RigidBody("b", Q, S, m, (sp.Symbol("Ia") * (S.x | S.x) + sp.Symbol("Ib") * (S.y | S.y)
                                            + sp.Symbol("Ic") * (S.z | S.z), Q))
            km = KanesMethod(N, q_ind=[q1, q2], u_ind=[u1, u2],
                             kd_eqs=[q1.diff(t) - u1, q2.diff(t) - u2])
            km.kanes_equations([body], [(S, -k * u2 * S.x + u1 * u2 * S.y)])
            results.append((km.mass_matrix, km.forcing))
        for a, b in zip(results[0], results[1]):
            assert sp.simplify(a - b) == sp.zeros(*a.shape)
    finally:
        _kane_module.msubs = fast
