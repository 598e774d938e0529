"""Hinged rigid body (solar panel): one rotation theta about hinge axis h2 (docs/effector-types.md)."""
from generator.model import ANY, DAMPER, INERTIA, NONNEGATIVE, POSITIVE, ROTATION, Model


def build() -> Model:
    m = Model("hinged_rigid_body", "hinged_rigid_bodies",
              "Rigid panel hinged to the hub, torsional spring and damper.", order=10)
    mass = m.scalar("mass", POSITIVE, "panel mass, kg")
    I_Sc_S = m.matrix3("I_Sc_S", INERTIA, "inertia about the panel center of mass, S components")
    d = m.scalar("d", POSITIVE, "distance from hinge point H to the center of mass Sc, m")
    k = m.scalar("k", NONNEGATIVE, "torsional spring, N m/rad")
    c = m.scalar("c", NONNEGATIVE, "torsional damper, N m s/rad", DAMPER)
    r_HB_B = m.vector3("r_HB_B", ANY, "hinge point H relative to B, m")
    dcm_HB = m.matrix3("dcm_HB", ROTATION, "hinge frame H from B")
    theta = m.coordinate("theta", "rotation about h2 from the hinge frame, rad")

    S = m.fixed_frame(dcm_HB).rotated(2, theta.q)
    m.rigid_body("panel", mass, I_Sc_S, S, r_HB_B - d * S.axis_B(1))
    m.add_potential(k * theta.q**2 / 2)
    m.add_generalized_force(theta, -c * theta.u)
    return m
