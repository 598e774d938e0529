"""Variable-speed control moment gyro, imbalanced and fully coupled: a gimbal frame G turning about
a hub-fixed gimbal axis (m3 of mount frame M, through the hub-fixed point M) carries a wheel W
spinning about an axis fixed in the gimbal (w3, through the point W fixed in the gimbal). The
wheel's center of mass may sit off its spin axis (static imbalance) and its inertia may have
products about the spin axis (dynamic imbalance); the gimbal has its own mass and inertia. Gimbal
and wheel each have a motor torque and a bearing damper."""
from generator.model import ACTUATOR, ANY, DAMPER, INERTIA, NONNEGATIVE, POSITIVE, ROTATION, Model


def build() -> Model:
    m = Model("vscmg", "vscmgs",
              "Variable-speed control moment gyro: gimbal about a hub-fixed axis carrying an "
              "imbalanced wheel, motor torques and bearing dampers on both axes.", order=90)
    mass_g = m.scalar("mass_g", POSITIVE, "gimbal mass (the wheel excluded), kg")
    I_Gc_G = m.matrix3("I_Gc_G", INERTIA, "gimbal inertia about its center of mass Gc, G components")
    r_GcM_G = m.vector3("r_GcM_G", ANY, "gimbal center of mass Gc relative to M, G components, m")
    mass_w = m.scalar("mass_w", POSITIVE, "wheel mass, kg")
    I_Wc_W = m.matrix3("I_Wc_W", INERTIA, "wheel inertia about its center of mass Wc, W components; "
                       "products with w3 are the dynamic imbalance")
    r_WcW_W = m.vector3("r_WcW_W", ANY, "wheel center of mass Wc relative to the spin-axis point W, "
                        "W components, m; its w1, w2 components are the static imbalance")
    r_MB_B = m.vector3("r_MB_B", ANY, "gimbal axis point M relative to B, m")
    dcm_MB = m.matrix3("dcm_MB", ROTATION, "gimbal mount frame M from B; the gimbal axis is m3")
    r_WM_G = m.vector3("r_WM_G", ANY, "spin-axis point W relative to M, G components (fixed in the gimbal), m")
    dcm_W0G = m.matrix3("dcm_W0G", ROTATION, "wheel frame at theta = 0 from G (fixed in the gimbal); "
                        "the spin axis is w3")
    gimbal_torque = m.scalar("gimbal_torque", ANY, "constant gimbal motor torque about m3 on the "
                             "gimbal, reacting on the hub, N m", ACTUATOR)
    c_g = m.scalar("c_g", NONNEGATIVE, "gimbal bearing damper, N m s/rad", DAMPER)
    wheel_torque = m.scalar("wheel_torque", ANY, "constant wheel motor torque about w3 on the wheel, "
                            "reacting on the gimbal, N m", ACTUATOR)
    c_w = m.scalar("c_w", NONNEGATIVE, "wheel bearing damper, N m s/rad", DAMPER)
    gamma = m.coordinate("gamma", "gimbal angle about m3 from M, rad")
    theta = m.coordinate("theta", "wheel angle about w3 relative to the gimbal, rad (its rate is "
                         "the wheel speed Omega)")

    G = m.fixed_frame(dcm_MB).rotated(3, gamma.q)
    W = G.fixed(dcm_W0G).rotated(3, theta.q)
    r_WB_B = r_MB_B + G.to_B(r_WM_G)
    m.rigid_body("gimbal", mass_g, I_Gc_G, G, r_MB_B + G.to_B(r_GcM_G))
    m.rigid_body("wheel", mass_w, I_Wc_W, W, r_WB_B + W.to_B(r_WcW_W))
    m.add_generalized_force(gamma, gimbal_torque - c_g * gamma.u)
    m.add_generalized_force(theta, wheel_torque - c_w * theta.u)
    return m
