"""Hinged rigid body chains: N rigid panels in series with parallel hinge axes, each panel with its
own mass, inertia, lengths, spring and damper (no identical-panel assumption). Panel 1 is hinged
to the hub as a hinged_rigid_body; panel i + 1 is hinged at the far end of panel i (distance l_i
along -s1 of panel i); theta_i is panel i's angle relative to panel i - 1 (to the hinge frame for
i = 1). `build()` lists the lengths generated: a chain of another length is one more entry."""
from generator.model import ANY, DAMPER, INERTIA, NONNEGATIVE, POSITIVE, ROTATION, Model

LENGTHS = (
    3,
    4,
)


def chain(n: int) -> Model:
    if n < 2:
        raise ValueError(f"a chain has at least two panels, not {n} (one is a hinged_rigid_body)")
    m = Model(f"hinged_rigid_body_chain_{n}", f"hinged_rigid_body_chains_{n}",
              f"{n} rigid panels in a chain, parallel hinges, each with spring and damper.",
              order=60)
    panels = []
    for i in range(1, n + 1):
        panel = {
            "mass": m.scalar(f"mass{i}", POSITIVE, f"panel {i} mass, kg"),
            "inertia": m.matrix3(f"I_S{i}c_S{i}", INERTIA,
                                 f"panel {i} inertia about its center of mass, S{i} components"),
            "d": m.scalar(f"d{i}", POSITIVE, f"hinge {i} to panel {i} center of mass, m"),
        }
        if i < n:
            panel["l"] = m.scalar(f"l{i}", POSITIVE, f"hinge {i} to hinge {i + 1} (panel {i} length), m")
        panel["k"] = m.scalar(f"k{i}", NONNEGATIVE, f"hinge {i} torsional spring, N m/rad")
        panel["c"] = m.scalar(f"c{i}", NONNEGATIVE, f"hinge {i} torsional damper, N m s/rad", DAMPER)
        panels.append(panel)
    r_H1B_B = m.vector3("r_H1B_B", ANY, "hinge 1 point relative to B, m")
    dcm_H1B = m.matrix3("dcm_H1B", ROTATION, "hinge 1 frame from B; every hinge axis is h2")
    thetas = [m.coordinate(f"theta{i}", "panel 1 rotation about h2 from the hinge frame, rad" if i == 1
                           else f"panel {i} rotation about the hinge axis relative to panel {i - 1}, rad")
              for i in range(1, n + 1)]

    # The hinges are parallel, so panel i is the hinge frame turned by theta1 + ... + theta_i about
    # h2 (rotations about one axis add): one angle per panel, not a product of i rotations.
    hinge_frame = m.fixed_frame(dcm_H1B)
    hinge_B = r_H1B_B
    angle = 0
    for i, (panel, theta) in enumerate(zip(panels, thetas), start=1):
        angle = angle + theta.q
        S = hinge_frame.rotated(2, angle)
        m.rigid_body(f"panel{i}", panel["mass"], panel["inertia"], S, hinge_B - panel["d"] * S.axis_B(1))
        m.add_potential(panel["k"] * theta.q**2 / 2)
        m.add_generalized_force(theta, -panel["c"] * theta.u)
        if i < n:
            hinge_B = hinge_B - panel["l"] * S.axis_B(1)
    return m


def build() -> list[Model]:
    return [chain(n) for n in LENGTHS]
