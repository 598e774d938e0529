"""Dual hinged rigid body: two panels in a chain with parallel hinge axes. Panel 1 is hinged to
the hub as a hinged_rigid_body; panel 2 is hinged at the far end of panel 1 (distance l1 along
-s1), and theta2 is its angle relative to panel 1."""
from generator.model import ANY, DAMPER, INERTIA, NONNEGATIVE, POSITIVE, ROTATION, Model


def build() -> Model:
    m = Model("dual_hinged_rigid_body", "dual_hinged_rigid_bodies",
              "Two rigid panels in a chain, parallel hinges, each with spring and damper.", order=50)
    mass1 = m.scalar("mass1", POSITIVE, "panel 1 mass, kg")
    I_S1c_S1 = m.matrix3("I_S1c_S1", INERTIA, "panel 1 inertia about its center of mass, S1 components")
    d1 = m.scalar("d1", POSITIVE, "hinge 1 to panel 1 center of mass, m")
    l1 = m.scalar("l1", POSITIVE, "hinge 1 to hinge 2 (panel 1 length), m")
    k1 = m.scalar("k1", NONNEGATIVE, "hinge 1 torsional spring, N m/rad")
    c1 = m.scalar("c1", NONNEGATIVE, "hinge 1 torsional damper, N m s/rad", DAMPER)
    mass2 = m.scalar("mass2", POSITIVE, "panel 2 mass, kg")
    I_S2c_S2 = m.matrix3("I_S2c_S2", INERTIA, "panel 2 inertia about its center of mass, S2 components")
    d2 = m.scalar("d2", POSITIVE, "hinge 2 to panel 2 center of mass, m")
    k2 = m.scalar("k2", NONNEGATIVE, "hinge 2 torsional spring, N m/rad")
    c2 = m.scalar("c2", NONNEGATIVE, "hinge 2 torsional damper, N m s/rad", DAMPER)
    r_H1B_B = m.vector3("r_H1B_B", ANY, "hinge 1 point relative to B, m")
    dcm_H1B = m.matrix3("dcm_H1B", ROTATION, "hinge 1 frame from B; both hinge axes are h2")
    theta1 = m.coordinate("theta1", "panel 1 rotation about h2 from the hinge frame, rad")
    theta2 = m.coordinate("theta2", "panel 2 rotation about the hinge axis (s2 of panel 1) relative to panel 1, rad")

    S1 = m.fixed_frame(dcm_H1B).rotated(2, theta1.q)
    S2 = S1.rotated(2, theta2.q)
    r_H2B_B = r_H1B_B - l1 * S1.axis_B(1)
    m.rigid_body("panel1", mass1, I_S1c_S1, S1, r_H1B_B - d1 * S1.axis_B(1))
    m.rigid_body("panel2", mass2, I_S2c_S2, S2, r_H2B_B - d2 * S2.axis_B(1))
    m.add_potential(k1 * theta1.q**2 / 2 + k2 * theta2.q**2 / 2)
    m.add_generalized_force(theta1, -c1 * theta1.u)
    m.add_generalized_force(theta2, -c2 * theta2.u)
    return m
