"""The rigid hub B: no coordinates of its own; its speeds are those of every effector."""
from generator.model import INERTIA, POSITIVE, Model


def build() -> Model:
    m = Model("rigid_hub", "hub", "Rigid hub with center of mass Bc.", hub=True)
    mass = m.scalar("mass", POSITIVE, "hub mass, kg")
    r_BcB_B = m.vector3("r_BcB_B", doc="hub center of mass Bc relative to B, m")
    I_Bc_B = m.matrix3("I_Bc_B", INERTIA, "hub inertia about Bc, B components, kg m^2")
    m.rigid_body("hub", mass, I_Bc_B, m.hub_frame(), r_BcB_B)
    return m
