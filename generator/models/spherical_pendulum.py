"""Spherical pendulum (fuel-slosh mode): a point mass on a massless rod of length l from a
hub-fixed pivot P, two angles, viscous damping of the mass's motion relative to the hub applied as
a torque about the pivot (moment arm included)."""
from generator.model import ANY, DAMPER, NONNEGATIVE, POSITIVE, ROTATION, Model


def build() -> Model:
    m = Model("spherical_pendulum", "spherical_pendulums",
              "Point mass on a massless rod from a hub-fixed pivot (slosh), two angles, damping "
              "torque about the pivot.", order=70)
    mass = m.scalar("mass", POSITIVE, "pendulum (slosh) mass, kg")
    l = m.scalar("l", POSITIVE, "rod length, pivot P to the mass, m")
    c = m.scalar("c", NONNEGATIVE, "viscous damping of the mass's velocity relative to the hub, "
                 "N s/m", DAMPER)
    r_PB_B = m.vector3("r_PB_B", ANY, "pivot point P relative to B, m")
    dcm_PB = m.matrix3("dcm_PB", ROTATION, "pivot frame P from B; at rest the rod points along -p3")
    phi = m.coordinate("phi", "rotation of the rod about p1 (first), rad")
    theta = m.coordinate("theta", "rotation of the rod about the once-turned 2-axis (second), rad; "
                         "singular at +-pi/2")

    # L = P turned by phi about p1, then by theta about its own 2-axis; the rod is -l3.
    L = m.fixed_frame(dcm_PB).rotated(1, phi.q).rotated(2, theta.q)
    rod_B = -l * L.axis_B(3)
    m.particle("bob", mass, r_PB_B + rod_B)
    # The damping force -c r' on the mass (r' = rod', its velocity relative to the hub) acts
    # through the rod: about the pivot it is the torque rod x (-c rod') on the rod, and the
    # opposite on the hub. Its power is -c |rod'|^2 <= 0.
    m.add_torque(rod_B.cross(-c * m.rate(rod_B)), on=L)
    return m
