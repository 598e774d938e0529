"""Linear spring-mass-damper (lumped fuel-slosh particle) moving along p_hat (docs/effector-types.md)."""
from generator.model import ANY, DAMPER, NONNEGATIVE, POSITIVE, UNIT_VECTOR, Model


def build() -> Model:
    m = Model("linear_spring_mass_damper", "linear_spring_mass_dampers",
              "Point mass on a spring and damper along a hub-fixed direction.", order=20)
    mass = m.scalar("mass", POSITIVE, "particle mass, kg")
    k = m.scalar("k", NONNEGATIVE, "spring, N/m")
    c = m.scalar("c", NONNEGATIVE, "damper, N s/m", DAMPER)
    r_PB_B = m.vector3("r_PB_B", ANY, "equilibrium point P relative to B, m")
    p_hat_B = m.vector3("p_hat_B", UNIT_VECTOR, "direction of motion, unit vector")
    rho = m.coordinate("rho", "displacement from P along p_hat, m")

    m.particle("particle", mass, r_PB_B + rho.q * p_hat_B)
    m.add_potential(k * rho.q**2 / 2)
    m.add_generalized_force(rho, -c * rho.u)
    return m
