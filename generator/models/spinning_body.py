"""Spinning body: a rigid body turning about a hub-fixed axis m3 through a hub-fixed point M
(reaction wheel, scanning instrument), with torsional spring, damper and constant motor torque."""
from generator.model import ACTUATOR, ANY, DAMPER, INERTIA, NONNEGATIVE, POSITIVE, ROTATION, Model


def build() -> Model:
    m = Model("spinning_body", "spinning_bodies",
              "Rigid body spinning about a hub-fixed axis, spring, damper and motor torque.", order=30)
    mass = m.scalar("mass", POSITIVE, "body mass, kg")
    I_Sc_S = m.matrix3("I_Sc_S", INERTIA, "inertia about the body center of mass Sc, S components")
    r_ScM_S = m.vector3("r_ScM_S", ANY, "center of mass Sc relative to the axis point M, S components, m")
    r_MB_B = m.vector3("r_MB_B", ANY, "axis point M relative to B, m")
    dcm_MB = m.matrix3("dcm_MB", ROTATION, "mount frame M from B; the spin axis is m3")
    k = m.scalar("k", NONNEGATIVE, "torsional spring, N m/rad")
    c = m.scalar("c", NONNEGATIVE, "torsional damper, N m s/rad", DAMPER)
    motor_torque = m.scalar("motor_torque", ANY, "constant motor torque about m3 on the body, N m",
                            ACTUATOR)
    theta = m.coordinate("theta", "rotation about m3 from the mount frame, rad")

    S = m.fixed_frame(dcm_MB).rotated(3, theta.q)
    m.rigid_body("rotor", mass, I_Sc_S, S, r_MB_B + S.dcm_FB.T * r_ScM_S)
    m.add_potential(k * theta.q**2 / 2)
    m.add_generalized_force(theta, motor_torque - c * theta.u)
    return m
