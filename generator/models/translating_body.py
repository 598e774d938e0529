"""Translating body: a rigid body with inertia sliding along a hub-fixed axis (deployable boom
tip mass, linear actuator), with spring, damper and constant motor force."""
from generator.model import ACTUATOR, ANY, DAMPER, INERTIA, NONNEGATIVE, POSITIVE, UNIT_VECTOR, Model


def build() -> Model:
    m = Model("translating_body", "translating_bodies",
              "Rigid body translating along a hub-fixed axis, spring, damper and motor force.",
              order=40)
    mass = m.scalar("mass", POSITIVE, "body mass, kg")
    I_Sc_B = m.matrix3("I_Sc_B", INERTIA, "inertia about the body center of mass Sc, B components")
    r_PB_B = m.vector3("r_PB_B", ANY, "center-of-mass position P at rho = 0, relative to B, m")
    p_hat_B = m.vector3("p_hat_B", UNIT_VECTOR, "direction of motion, unit vector")
    k = m.scalar("k", NONNEGATIVE, "spring, N/m")
    c = m.scalar("c", NONNEGATIVE, "damper, N s/m", DAMPER)
    motor_force = m.scalar("motor_force", ANY, "constant motor force along p_hat on the body, N",
                           ACTUATOR)
    rho = m.coordinate("rho", "displacement from P along p_hat, m")

    m.rigid_body("slider", mass, I_Sc_B, m.hub_frame(), r_PB_B + rho.q * p_hat_B)
    m.add_potential(k * rho.q**2 / 2)
    m.add_generalized_force(rho, motor_force - c * rho.u)
    return m
