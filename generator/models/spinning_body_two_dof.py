"""Two-degree-of-freedom spinning body: body 1 turns about a hub-fixed axis (m3 of mount frame M1
through the hub-fixed point M1), body 2 about an axis fixed in body 1 (m3 of mount frame M2, fixed
in body 1, through the point M2 fixed in body 1): a dual-axis gimbal, a solar array drive with a
second axis. Each axis has a torsional spring, damper and constant motor torque; general inertias
and centers of mass."""
from generator.model import ACTUATOR, ANY, DAMPER, INERTIA, NONNEGATIVE, POSITIVE, ROTATION, Model


def build() -> Model:
    m = Model("spinning_body_two_dof", "spinning_bodies_two_dof",
              "Two rigid bodies, the first spinning about a hub-fixed axis, the second about an axis "
              "fixed in the first, each with spring, damper and motor torque.", order=80)
    mass1 = m.scalar("mass1", POSITIVE, "body 1 mass, kg")
    I_S1c_S1 = m.matrix3("I_S1c_S1", INERTIA, "body 1 inertia about its center of mass S1c, S1 components")
    r_S1cM1_S1 = m.vector3("r_S1cM1_S1", ANY, "S1c relative to the axis 1 point M1, S1 components, m")
    mass2 = m.scalar("mass2", POSITIVE, "body 2 mass, kg")
    I_S2c_S2 = m.matrix3("I_S2c_S2", INERTIA, "body 2 inertia about its center of mass S2c, S2 components")
    r_S2cM2_S2 = m.vector3("r_S2cM2_S2", ANY, "S2c relative to the axis 2 point M2, S2 components, m")
    r_M1B_B = m.vector3("r_M1B_B", ANY, "axis 1 point M1 relative to B, m")
    dcm_M1B = m.matrix3("dcm_M1B", ROTATION, "mount frame M1 from B; axis 1 is m1_3")
    r_M2M1_S1 = m.vector3("r_M2M1_S1", ANY, "axis 2 point M2 relative to M1, S1 components (fixed in body 1), m")
    dcm_M2S1 = m.matrix3("dcm_M2S1", ROTATION, "mount frame M2 from S1 (fixed in body 1); axis 2 is m2_3")
    k1 = m.scalar("k1", NONNEGATIVE, "axis 1 torsional spring, N m/rad")
    c1 = m.scalar("c1", NONNEGATIVE, "axis 1 torsional damper, N m s/rad", DAMPER)
    motor_torque1 = m.scalar("motor_torque1", ANY, "constant motor torque about m1_3 on body 1, "
                             "reacting on the hub, N m", ACTUATOR)
    k2 = m.scalar("k2", NONNEGATIVE, "axis 2 torsional spring, N m/rad")
    c2 = m.scalar("c2", NONNEGATIVE, "axis 2 torsional damper, N m s/rad", DAMPER)
    motor_torque2 = m.scalar("motor_torque2", ANY, "constant motor torque about m2_3 on body 2, "
                             "reacting on body 1, N m", ACTUATOR)
    theta1 = m.coordinate("theta1", "body 1 rotation about m1_3 from M1, rad")
    theta2 = m.coordinate("theta2", "body 2 rotation about m2_3 from M2 (relative to body 1), rad")

    S1 = m.fixed_frame(dcm_M1B).rotated(3, theta1.q)
    S2 = S1.fixed(dcm_M2S1).rotated(3, theta2.q)
    r_M2B_B = r_M1B_B + S1.to_B(r_M2M1_S1)
    m.rigid_body("body1", mass1, I_S1c_S1, S1, r_M1B_B + S1.to_B(r_S1cM1_S1))
    m.rigid_body("body2", mass2, I_S2c_S2, S2, r_M2B_B + S2.to_B(r_S2cM2_S2))
    m.add_potential(k1 * theta1.q**2 / 2 + k2 * theta2.q**2 / 2)
    m.add_generalized_force(theta1, motor_torque1 - c1 * theta1.u)
    m.add_generalized_force(theta2, motor_torque2 - c2 * theta2.u)
    return m
