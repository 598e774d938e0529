"""Declarative effector models: parameters, coordinates, bodies and internal forces.

A model file builds one `Model` and declares what the effector *is*; it never states an equation
of motion. Everything is expressed in hub (B) components. The Kane engine derives the rest.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field

import sympy as sp

SCALAR, VECTOR3, MATRIX3 = "scalar", "vector3", "matrix3"


@dataclass(frozen=True)
class Term:
    """One word of a vocabulary the runtime shares: `name` is the C++ enumerator (what model files
    pass, rendered into common.h's enum), `label` how the Python registry words it (its
    effector_types() "rule" and "role"), `doc` the enumerator's comment in common.h."""
    name: str
    label: str
    doc: str


# Validation rules understood by the runtime's scenario loader (ParamRule in common.h, rendered
# from this table).
RULES = (
    Term("kAny", "any finite value", "any finite value"),
    Term("kPositive", "> 0", "> 0"),
    Term("kNonNegative", ">= 0", ">= 0"),
    Term("kUnitVector", "unit vector", "|v| = 1 within 1e-9"),
    Term("kRotation", "rotation matrix", "orthonormal with determinant +1 within 1e-9"),
    Term("kInertia", "inertia matrix",
         "symmetric positive-definite, triangle inequality on principal moments"),
)
ANY, POSITIVE, NONNEGATIVE, UNIT_VECTOR, ROTATION, INERTIA = (t.name for t in RULES)
# What a parameter does to the energy (ParamRole in common.h, rendered from this table): a damper
# only removes energy, an actuator (motor) puts work in. Every parameter of a nonconservative
# force must have one, so that generic tests can switch them off to check conservation.
ROLES = (
    Term("kNone", "", "no load of its own to switch off"),
    Term("kDamper", "damper", "only removes energy"),
    Term("kActuator", "actuator", "puts work in (a motor)"),
)
NO_ROLE, DAMPER, ACTUATOR = (t.name for t in ROLES)

# Units. Every parameter and coordinate has them, and the generator refuses a model where one has
# none (generated/manifest.json carries them to the tools and to Python). A doc string states them
# as its last clause, ", <units>", before any note that follows a "; " or " (":
#     "panel mass, kg"    "wheel angle about w3 relative to the gimbal, rad (its rate is ...)"
# with <units> one of UNITS (extend it for a new unit). A rule may imply them instead: an inertia
# is in kg m^2, a rotation matrix or unit vector is dimensionless ("1"); a doc that states them
# too must agree. Where neither says, pass `units=` (and keep them out of the doc).
DIMENSIONLESS = "1"
UNITS = (DIMENSIONLESS, "kg", "m", "kg m^2", "N", "N m", "N/m", "N s/m", "N m/rad", "N m s/rad",
         "rad", "m/s", "rad/s")
RULE_UNITS = {UNIT_VECTOR: DIMENSIONLESS, ROTATION: DIMENSIONLESS, INERTIA: "kg m^2"}
_STATED_UNITS = re.compile(
    r", (?P<units>" + "|".join(re.escape(u) for u in sorted(UNITS, key=len, reverse=True)) +
    r")(?=$|; | \()")


def stated_units(doc: str) -> tuple[str, str | None]:
    """(meaning, units) of a doc string: the ", <units>" clause taken out, or (doc, None) when
    it states none. Two such clauses are refused (which would be meant?)."""
    found = list(_STATED_UNITS.finditer(doc))
    if len(found) > 1:
        raise ValueError(f"'{doc}' states units twice ({', '.join(m['units'] for m in found)})")
    if not found:
        return doc, None
    return doc[:found[0].start()] + doc[found[0].end():], found[0]["units"]


def _resolve_units(what: str, doc: str, rule: str | None, declared: str | None) -> str | None:
    """The units of a field by the convention above, or None when nothing determines them;
    raises on a contradiction."""
    stated = stated_units(doc)[1]
    if declared is not None:
        if declared not in UNITS:
            raise ValueError(f"{what}: units '{declared}' are not in generator.model.UNITS "
                             f"({', '.join(UNITS)}): add them there if they are right")
        if stated is not None:
            raise ValueError(f"{what}: units given twice (units='{declared}' and the doc's "
                             f"', {stated}'): state them once")
    given = declared if declared is not None else stated
    implied = RULE_UNITS.get(rule)
    if given is not None and implied is not None and given != implied:
        raise ValueError(f"{what}: units '{given}' contradict rule {rule}, which implies '{implied}'")
    return given if given is not None else implied


@dataclass
class Param:
    name: str
    shape: str
    rule: str
    doc: str
    value: object  # sympy Symbol, 3x1 or 3x3 Matrix of Symbols
    role: str = NO_ROLE
    declared_units: str | None = None  # `units=`, for a doc that cannot state them

    @property
    def units(self) -> str | None:
        """Units by the convention above (UNITS); None when nothing determines them."""
        return _resolve_units(f"parameter {self.name}", self.doc, self.rule, self.declared_units)

    @property
    def meaning(self) -> str:
        """The doc string without its units clause."""
        return stated_units(self.doc)[0]


@dataclass
class Coordinate:
    name: str
    q: sp.Symbol      # the coordinate
    u: sp.Symbol      # its rate (generalized speed)
    doc: str
    declared_units: str | None = None

    @property
    def units(self) -> str | None:
        return _resolve_units(f"coordinate {self.name}", self.doc, None, self.declared_units)

    @property
    def rate_units(self) -> str | None:
        """Units of its rate (the generalized speed): units per second."""
        units = self.units
        return None if units is None else "1/s" if units == DIMENSIONLESS else f"{units}/s"

    @property
    def meaning(self) -> str:
        return stated_units(self.doc)[0]


@dataclass
class Body:
    name: str
    mass: sp.Expr
    r_B: sp.Matrix           # center of mass relative to B, B components
    dcm_FB: sp.Matrix        # body frame F from B (identity for a particle)
    omega_FB_B: sp.Matrix    # angular velocity of F relative to B, B components, linear in rates
    inertia_F: sp.Matrix     # inertia about the center of mass, F components (zero for a particle)
    # How F was reached from B: dcm_FB = factors[-1] * ... * factors[0], each factor a constant
    # mounting dcm or one elementary rotation (for derivations that want the chain, not the
    # product; the engine uses dcm_FB and omega_FB_B).
    factors: tuple = ()
    # The last rotation that turned F, as (axis in B components, angle), for drawing the hinge or
    # spin axis; None for a particle or a body that turns with the hub or a fixed frame.
    joint: tuple | None = None


def _vanishes(expr) -> bool:
    entries = list(expr) if isinstance(expr, sp.MatrixBase) else [expr]
    return all(sp.simplify(e) == 0 for e in entries)


def _elementary_rotation(axis: int, angle: sp.Expr) -> sp.Matrix:
    """dcm of a frame rotated by `angle` about its parent's axis `axis` (1, 2 or 3)."""
    c, s = sp.cos(angle), sp.sin(angle)
    if axis == 1:
        return sp.Matrix([[1, 0, 0], [0, c, s], [0, -s, c]])
    if axis == 2:
        return sp.Matrix([[c, 0, -s], [0, 1, 0], [s, 0, c]])
    if axis == 3:
        return sp.Matrix([[c, s, 0], [-s, c, 0], [0, 0, 1]])
    raise ValueError(f"rotation axis must be 1, 2 or 3, not {axis}")


@dataclass
class Torque:
    """An internal torque pair: torque_B (B components) on the bodies moving with `on`, and its
    reaction on those moving with `against` (the hub when None)."""
    torque_B: sp.Matrix
    on: "Frame"
    against: "Frame | None"


@dataclass
class Frame:
    """A frame F known by dcm_FB and its angular velocity relative to B (B components). `factors`
    records how it was built: dcm_FB = factors[-1] * ... * factors[0] (see Body.factors)."""
    dcm_FB: sp.Matrix
    omega_FB_B: sp.Matrix
    model: "Model" = field(repr=False)
    factors: tuple = field(default=(), repr=False)
    joint: tuple | None = field(default=None, repr=False)  # Body.joint

    def rotated(self, axis: int, angle: sp.Expr) -> "Frame":
        """The frame reached by rotating this one by `angle` (a coordinate) about its own axis."""
        axis_B = self.axis_B(axis)
        angle_rate = sum((sp.diff(angle, c.q) * c.u for c in self.model.coordinates), sp.Integer(0))
        rotation = _elementary_rotation(axis, angle)
        return Frame(rotation * self.dcm_FB, self.omega_FB_B + angle_rate * axis_B, self.model,
                     self.factors + (rotation,), (axis_B, angle))

    def fixed(self, dcm_CF: sp.Matrix) -> "Frame":
        """A frame C fixed in this one (dcm_CF from this frame F to C): it turns with F, so a
        second rotation axis can be carried by a moving frame (`F.fixed(dcm).rotated(3, q)`)."""
        return Frame(sp.Matrix(dcm_CF) * self.dcm_FB, self.omega_FB_B, self.model,
                     self.factors + (sp.Matrix(dcm_CF),), self.joint)

    def axis_B(self, axis: int) -> sp.Matrix:
        """Unit vector `axis` (1, 2 or 3) of this frame in B components."""
        return self.dcm_FB[axis - 1, :].T

    def to_B(self, v_F: sp.Matrix) -> sp.Matrix:
        """B components of a vector given in this frame's components (a point fixed in a moving
        body: `origin_B + F.to_B(r_F)`)."""
        return self.dcm_FB.T * sp.Matrix(v_F)


class Model:
    def __init__(self, type_name: str, list_name: str, doc: str, order: int = 100, hub: bool = False):
        self.type_name = type_name
        self.list_name = list_name
        self.doc = doc
        self.order = order
        self.is_hub = hub
        self.params: list[Param] = []
        self.coordinates: list[Coordinate] = []
        self.bodies: list[Body] = []
        self.potential = sp.Integer(0)
        self.nonconservative: dict[str, sp.Expr] = {}
        self.torques: list[Torque] = []

    # --- parameters -------------------------------------------------------------------------
    def _add(self, name, shape, rule, doc, value, role=NO_ROLE, units=None):
        if any(p.name == name for p in self.params):
            raise ValueError(f"{self.type_name}: parameter {name} declared twice")
        if rule not in {t.name for t in RULES} or role not in {t.name for t in ROLES}:
            raise ValueError(f"{self.type_name}: parameter {name}: unknown rule {rule} or role {role}")
        param = Param(name, shape, rule, doc, value, role, units)
        try:
            param.units  # a contradiction is refused here; missing units by missing_units()
        except ValueError as e:
            raise ValueError(f"{self.type_name}: {e}") from None
        self.params.append(param)
        return value

    def scalar(self, name: str, rule: str = ANY, doc: str = "", role: str = NO_ROLE,
               units: str | None = None):
        return self._add(name, SCALAR, rule, doc, sp.Symbol(f"p_{name}"), role, units)

    def vector3(self, name: str, rule: str = ANY, doc: str = "", units: str | None = None):
        return self._add(name, VECTOR3, rule, doc,
                         sp.Matrix([sp.Symbol(f"p_{name}_{i}") for i in range(3)]), units=units)

    def matrix3(self, name: str, rule: str = ANY, doc: str = "", units: str | None = None):
        symmetric = rule == INERTIA
        def entry(i, j):
            if symmetric and j < i:
                i, j = j, i
            return sp.Symbol(f"p_{name}_{i}{j}")
        return self._add(name, MATRIX3, rule, doc, sp.Matrix(3, 3, lambda i, j: entry(i, j)),
                         units=units)

    # --- coordinates and bodies ---------------------------------------------------------------
    def coordinate(self, name: str, doc: str = "", units: str | None = None) -> Coordinate:
        c = Coordinate(name, sp.Symbol(f"q_{name}"), sp.Symbol(f"u_{name}"), doc, units)
        try:
            c.units
        except ValueError as e:
            raise ValueError(f"{self.type_name}: {e}") from None
        self.coordinates.append(c)
        return c

    def missing_units(self) -> list[str]:
        """The parameters and coordinates whose units nothing determines (the generator refuses
        a model with any)."""
        return ([f"parameter {p.name}" for p in self.params if p.units is None] +
                [f"coordinate {c.name}" for c in self.coordinates if c.units is None])

    def hub_frame(self) -> Frame:
        return Frame(sp.eye(3), sp.zeros(3, 1), self)

    def fixed_frame(self, dcm_FB: sp.Matrix) -> Frame:
        return Frame(sp.Matrix(dcm_FB), sp.zeros(3, 1), self, (sp.Matrix(dcm_FB),))

    def rigid_body(self, name: str, mass, inertia_F: sp.Matrix, frame: Frame, r_B: sp.Matrix):
        self.bodies.append(Body(name, mass, sp.Matrix(r_B), frame.dcm_FB, frame.omega_FB_B,
                                sp.Matrix(inertia_F), frame.factors, frame.joint))

    def particle(self, name: str, mass, r_B: sp.Matrix):
        self.bodies.append(Body(name, mass, sp.Matrix(r_B), sp.eye(3), sp.zeros(3, 1),
                                sp.zeros(3, 3)))

    def rate(self, expr):
        """Time derivative as seen from B of an expression in this model's coordinates (a position
        r_B gives the velocity relative to B, r_B')."""
        zero = sp.zeros(*expr.shape) if isinstance(expr, sp.MatrixBase) else sp.Integer(0)
        return sum((sp.diff(expr, c.q) * c.u for c in self.coordinates), zero)

    # --- internal loads -----------------------------------------------------------------------
    def add_potential(self, energy: sp.Expr):
        """Potential energy of internal springs; its negative gradient loads the coordinates."""
        self.potential += energy

    def add_generalized_force(self, coordinate: Coordinate, force: sp.Expr):
        """A nonconservative internal load (damper, motor) on one coordinate; its parameters must
        be declared with role DAMPER or ACTUATOR."""
        self.nonconservative[coordinate.name] = self.nonconservative.get(
            coordinate.name, sp.Integer(0)) + force

    def add_torque(self, torque_B: sp.Matrix, on: Frame, against: Frame | None = None):
        """A nonconservative internal torque (a damper or motor between two bodies): torque_B, in
        B components, acts on the bodies moving with frame `on` and its reaction on those moving
        with `against` (default: the hub). The engine turns it into generalized forces through the
        partial angular velocities of `on` relative to `against`, so a torque about a pivot is
        declared as what it is (r x F), not pre-projected onto the coordinates. Its parameters
        must be declared with role DAMPER or ACTUATOR, as for add_generalized_force."""
        for frame in (on, against):
            if frame is not None and frame.model is not self:
                raise ValueError(f"{self.type_name}: a torque on a frame of another model")
        self.torques.append(Torque(sp.Matrix(torque_B), on, against))

    def _loads(self):
        """(description, expression) of every nonconservative load."""
        out = [(f"the nonconservative force on {name}", force)
               for name, force in self.nonconservative.items()]
        out += [(f"torque {i}", sp.Matrix(t.torque_B)) for i, t in enumerate(self.torques)]
        return out

    def check(self):
        """Declaration errors that would otherwise surface as wrong physics."""
        scalars = {p.value: p for p in self.params if p.shape == SCALAR}
        switched = {p.value: 0 for p in self.params if p.role != NO_ROLE}
        for what, load in self._loads():
            # Generic tests switch loads off by zeroing their DAMPER and ACTUATOR parameters: each
            # load must vanish then (a geometric factor such as a moment arm may appear in it).
            if not _vanishes(sp.sympify(load).xreplace(switched)):
                stray = sorted(scalars[s].name for s in load.free_symbols & set(scalars)
                               if scalars[s].role == NO_ROLE)
                raise ValueError(f"{self.type_name}: {what} does not vanish with its DAMPER and "
                                 f"ACTUATOR parameters zero (parameters without a role in it: "
                                 f"{', '.join(stray) or 'none'})")
        for p in self.params:
            if p.role != NO_ROLE and not any(p.value in sp.sympify(load).free_symbols
                                             for _, load in self._loads()):
                raise ValueError(f"{self.type_name}: parameter {p.name} has role {p.role} but "
                                 "appears in no nonconservative load")
