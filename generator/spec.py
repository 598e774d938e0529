"""What every generated effector offers, declared once: the output structs of common.h and the
functions each effector header defines.

The templates render the structs, every signature, the definitions and the convenience overloads
from these tables; codegen fills each function's output fields from the derivation's entries of
the same names and refuses a field without one, so a renamed output fails generation instead of
drifting between the Python and the C++.
"""
from __future__ import annotations

from dataclasses import dataclass

from generator.model import MATRIX3, SCALAR, VECTOR3

N = "N"  # a dimension equal to the effector's number of coordinates
K = "K"  # a dimension equal to the effector's number of precomputed constants
NB = "NB"  # a dimension equal to the effector's number of bodies


@dataclass(frozen=True)
class Shape:
    """An Eigen shape; 1 x 1 is a Scalar. A dimension is a number or N or K."""
    rows: int | str
    cols: int | str = 1

    def bind(self, sizes: dict) -> "Shape":
        return Shape(sizes.get(self.rows, self.rows), sizes.get(self.cols, self.cols))


SCALAR_SHAPE, VEC3, MAT3, VEC6, MAT6 = Shape(1), Shape(3), Shape(3, 3), Shape(6), Shape(6, 6)
PARAM_SHAPES = {SCALAR: SCALAR_SHAPE, VECTOR3: VEC3, MATRIX3: MAT3}


@dataclass(frozen=True)
class Field:
    name: str
    shape: Shape
    doc: str = ""
    symmetric: bool = False    # computed on and above the diagonal, mirrored below
    transpose_of: str = ""     # filled as the transpose of another field


@dataclass(frozen=True)
class Struct:
    name: str
    doc: tuple                 # comment lines above the struct
    fields: tuple

    @property
    def sized(self) -> bool:
        """Templated on the number of coordinates N as well as Scalar."""
        return any(N in (f.shape.rows, f.shape.cols) for f in self.fields)


KANE_TERMS = Struct("KaneTerms", (
    "Unknown accelerations are x = [rDDot_BN_B; omegaDot_BN_B; qDDot]: the inertial acceleration of",
    "point B and the inertial angular acceleration of B, both in B components, then coordinates.",
    "An effector's share of the system equations M x = f, split into hub (h) and coordinate (q) parts.",
    "The hub-coordinate block is M_hq = M_qh^T (Kane's mass matrix is symmetric).",
), (Field("M_hh", MAT6, symmetric=True), Field("M_qh", Shape(N, 6)),
    Field("M_qq", Shape(N, N), symmetric=True), Field("f_h", VEC6), Field("f_q", Shape(N))))

BACK_SUB_TERMS = Struct("BackSubTerms", (
    "Back-substitution form qDDot = ab * [rDDot_BN_B; omegaDot_BN_B] + c, where ab = [a^T b^T],",
    "and the effector's contributions to the hub's blocks and right-hand sides.",
), (Field("ab", Shape(N, 6)), Field("c", Shape(N)), Field("A", MAT3, symmetric=True),
    Field("B", MAT3), Field("C", MAT3, "B^T", transpose_of="B"), Field("D", MAT3, symmetric=True),
    Field("vecTrans", VEC3), Field("vecRot", VEC3)))

MASS_PROPERTIES = Struct("MassProperties", (
    "Mass properties of an effector's bodies about point B in B components, with their derivatives",
    "as seen from B (primes).",
), (Field("mass", SCALAR_SHAPE), Field("firstMoment_B", VEC3, "sum of m_i r_iB_B"),
    Field("firstMomentPrime_B", VEC3, "sum of m_i r_iB_B'"),
    Field("I_B", MAT3, "inertia about B", symmetric=True), Field("IPrime_B", MAT3, symmetric=True)))

FIRST_MOMENT = Struct("FirstMoment", (
    "The part of MassProperties that locates the center of mass.",
), (Field("mass", SCALAR_SHAPE), Field("firstMoment_B", VEC3, "sum of m_i r_iB_B")))

ENERGY_MOMENTUM = Struct("EnergyMomentum", (
    "Energy and momentum of an effector's bodies. Momenta use inertial velocities, B components;",
    "angular momentum is about point B.",
), (Field("kineticEnergy", SCALAR_SHAPE), Field("potentialEnergy", SCALAR_SHAPE),
    Field("linearMomentum_B", VEC3), Field("angularMomentum_B", VEC3)))

LOAD_POWERS = Struct("LoadPowers", (
    "The power of an effector's internal nonconservative loads (the energy balance's terms).",
), (Field("damperPower", SCALAR_SHAPE, "the dampers' power, W (never positive)"),
    Field("actuatorPower", SCALAR_SHAPE, "the actuators' (motors') power, W")))

# Each effector's own struct of precomputed parameter-only values (rendered in its header).
CONSTANTS = Struct("Constants", (), (Field("c", Shape(K)),))

# Each effector's own struct of its bodies' poses relative to the hub, one column per body in the
# model's declaration order (rendered in its header: the number of bodies is the type's).
BODY_POSES = Struct("BodyPoses", (
    "Every body's pose relative to the hub, one column per body (kBodyNames): for drawing it.",
), (Field("mass", Shape(1, NB), "body mass"),
    Field("r_B", Shape(3, NB), "center of mass relative to B, B components"),
    Field("dcm_FB", Shape(9, NB), "body frame F from B, row-major (identity for a point mass)"),
    Field("I_F", Shape(9, NB), "inertia about the center of mass, F components, row-major"),
    Field("axis_B", Shape(3, NB), "unit hinge or spin axis that last turned the body (zero: none)"),
    Field("axisPoint_B", Shape(3, NB), "a point of that axis relative to B, B components")))

# Structs rendered in each effector's header, sized by that effector.
OWN_STRUCTS = (CONSTANTS, BODY_POSES)

COMMON_STRUCTS = (KANE_TERMS, BACK_SUB_TERMS, MASS_PROPERTIES, FIRST_MOMENT, ENERGY_MOMENTUM,
                  LOAD_POWERS)


@dataclass(frozen=True)
class Argument:
    name: str
    type: Shape | str          # an Eigen shape, or a type of the effector's struct
    # Which symbols it carries (codegen's key): a parameter, a coordinate or a rate, a hub speed.
    carries: str


ARGUMENTS = {a.name: a for a in (
    Argument("p", "Params", "params"),
    Argument("k", "Constants", "constants"),
    Argument("q", "Coords", "coordinates"),
    Argument("qDot", "Coords", "rates"),
    Argument("v_BN_B", VEC3, "v_BN_B"),
    Argument("omega_BN_B", VEC3, "omega_BN_B"),
)}


@dataclass(frozen=True)
class Function:
    """One generated function: `static void name(inputs..., Output* out)`. Its output fields come
    from the derivation's dict `source` (kane.Derivation's attribute, or codegen's reductions)."""
    name: str
    doc: str
    inputs: tuple
    output: Struct
    source: str
    convenience: bool = False  # also an overload without `k` that precomputes it on every call

    @property
    def hoists(self) -> bool:
        """Takes its parameter-only subexpressions from the precomputed constants `k`."""
        return "k" in self.inputs


_HOT = ("p", "k", "q", "qDot", "omega_BN_B")

# In the order the header defines them. Bodies are computed with every function that hoists
# first, then precompute (whose outputs are what they hoisted), then the rest.
FUNCTIONS = (
    Function("precompute", "Parameter-only subexpressions of the functions that take `k`.",
             ("p",), CONSTANTS, "constants"),
    Function("kaneTerms",
             "Kane's equations of this effector's bodies: M x = f with x = [rDDot_BN_B; "
             "omegaDot_BN_B; qDDot]; gravity excluded (it shifts rDDot uniformly).",
             _HOT, KANE_TERMS, "kane_terms", convenience=True),
    Function("backSubstitution",
             "Kane terms with this effector's coordinates eliminated: qDDot = ab * [rDDot_BN_B; "
             "omegaDot_BN_B] + c, and the contributions to the hub's A, B, C, D, vecTrans, vecRot.",
             _HOT, BACK_SUB_TERMS, "back_substitution", convenience=True),
    Function("firstMoment", "Mass and first moment about B: what the center of mass needs (gravity).",
             ("p", "k", "q"), FIRST_MOMENT, "mass_properties"),
    Function("massProperties", "Mass, first moment and inertia about B with their B-frame rates.",
             ("p", "q", "qDot"), MASS_PROPERTIES, "mass_properties"),
    Function("energyMomentum",
             "Kinetic and potential energy, linear momentum and angular momentum about B.",
             ("p", "q", "qDot", "v_BN_B", "omega_BN_B"), ENERGY_MOMENTUM, "energy_momentum"),
    Function("loadPowers",
             "The power of the dampers and of the actuators (motors): qDot . Q of each role.",
             ("p", "q", "qDot"), LOAD_POWERS, "load_powers"),
    Function("bodyPoses", "Every body's mass, pose and joint axis relative to the hub (drawing).",
             ("p", "q"), BODY_POSES, "body_poses"),
)
