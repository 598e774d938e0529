"""Independent textbook derivation of the backsub spacecraft with sympy.physics.mechanics.

Shares no code with generator/: the system (hub, hinged rigid bodies, linear spring-mass-dampers,
external force and torque) is built from ReferenceFrame/Point/RigidBody/Particle and Kane's
method, with every parameter and state a symbol, then lambdified to mpmath so that the oracle's own
round-off (about 1e-30) is negligible next to the double-precision code under test.

Conventions (docs/conventions.md):
- Coordinates q: r_BN_N (3), MRP sigma_BN (3), theta_i, rho_j.  The hub's frames, points and
  kinematic equations are sympy_hub.py's (shared with model_bridge.py; the N->B orientation from
  the MRP's quaternion, with SymPy's own quaternion convention, checked in check_sympy_conventions).
- Speeds u: u1..u3 = inertial velocity of B in N components, u4..u6 = omega_BN_B in B components,
  then theta_dot_i (hinged first), then rho_dot_j.  Kane's M u' = f therefore has
  u' = [d/dt v_BN_N (N components); omegaDot_BN_B; qDDot].
"""

import time

import mpmath
import sympy as sp
from sympy.physics.mechanics import (KanesMethod, Particle, Point, ReferenceFrame, RigidBody,
                                     dynamicsymbols, inertia, kinetic_energy, angular_momentum)
from sympy_hub import Hub, vec
from sympy.physics.vector import Vector, express

mpmath.mp.dps = 40




def _cm(body):
    return body.point if isinstance(body, Particle) else body.masscenter


def _symvec(name):
    return sp.Matrix(sp.symbols(f"{name}_0:3"))


def _sym_mat(name):
    return sp.Matrix(3, 3, sp.symbols(f"{name}_0:3_0:3"))


def _sym_inertia(name):
    """Symmetric inertia: 6 independent symbols, returned as a 3x3 Matrix."""
    xx, yy, zz, xy, yz, zx = sp.symbols(f"{name}_xx {name}_yy {name}_zz {name}_xy {name}_yz {name}_zx")
    return sp.Matrix([[xx, xy, zx], [xy, yy, yz], [zx, yz, zz]]), (xx, yy, zz, xy, yz, zx)


class KaneModel:
    """Symbolic model with n_hinged panels and n_slosh particles; numeric evaluation by evaluate()."""

    def __init__(self, n_hinged, n_slosh, numeric=True):
        """numeric=False skips lambdifying the outputs (evaluate() is then unavailable): for
        callers that only want the symbolic KanesMethod, such as its linearize()."""
        t0 = time.perf_counter()
        self.n_hinged, self.n_slosh = n_hinged, n_slosh
        n_eff = n_hinged + n_slosh
        t = dynamicsymbols._t

        # ---- coordinates and speeds
        r = dynamicsymbols("x y z")
        s = dynamicsymbols("s1:4")
        th = dynamicsymbols(f"theta1:{n_hinged + 1}") if n_hinged else []
        rh = dynamicsymbols(f"rho1:{n_slosh + 1}") if n_slosh else []
        th = list(th) if isinstance(th, (list, tuple)) else [th]
        rh = list(rh) if isinstance(rh, (list, tuple)) else [rh]
        q = list(r) + list(s) + th + rh
        u = list(dynamicsymbols(f"u1:{7 + n_eff}"))
        self.q, self.u = q, u
        uv, uw, ue = u[0:3], u[3:6], u[6:]

        # ---- parameters (all symbols; values supplied at evaluation)
        self.params = []  # (symbol, getter(description) -> float)
        def par(sym, getter):
            self.params.append((sym, getter))
            return sym

        m_hub = par(sp.Symbol("m_hub"), lambda d: d["hub"]["mass"])
        r_BcB = _symvec("r_BcB")
        for i in range(3):
            par(r_BcB[i], lambda d, i=i: d["hub"]["r_BcB_B"][i])
        I_hub, I_hub_syms = _sym_inertia("I_hub")
        for sym, (a, b) in zip(I_hub_syms, [(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (2, 0)]):
            par(sym, lambda d, a=a, b=b: d["hub"]["I_Bc_B"][a][b])
        F_B = _symvec("F_B")
        L_B = _symvec("L_B")
        for i in range(3):
            par(F_B[i], lambda d, i=i: d["external"]["force_B"][i])
            par(L_B[i], lambda d, i=i: d["external"]["torque_B"][i])

        # ---- frames and points of the hub
        hub_frames = Hub(r, s, uv, uw)
        N, B, O, Bp = hub_frames.N, hub_frames.B, hub_frames.O, hub_frames.point
        Bc = Point("Bc")
        Bc.set_pos(Bp, vec(B, r_BcB))
        Bc.set_vel(N, Bp.vel(N) + (B.ang_vel_in(N) ^ Bc.pos_from(Bp)))
        hub = RigidBody("hub", Bc, B, m_hub,
                        (inertia(B, I_hub[0, 0], I_hub[1, 1], I_hub[2, 2], I_hub[0, 1], I_hub[1, 2],
                                 I_hub[2, 0]), Bc))
        bodies = [hub]
        loads = [(Bp, vec(B, F_B)), (B, vec(B, L_B))]
        springs = []  # potential energy terms
        self.frames = {"N": N, "B": B}
        self.points = {"O": O, "B": Bp}

        # ---- hinged rigid bodies
        for i in range(n_hinged):
            key = "hinged_rigid_bodies"
            m = par(sp.Symbol(f"m_S{i}"), lambda d, key=key, i=i: d[key][i]["mass"])
            dd = par(sp.Symbol(f"d_S{i}"), lambda d, key=key, i=i: d[key][i]["d"])
            kk = par(sp.Symbol(f"k_S{i}"), lambda d, key=key, i=i: d[key][i]["k"])
            cc = par(sp.Symbol(f"c_S{i}"), lambda d, key=key, i=i: d[key][i]["c"])
            r_HB = _symvec(f"r_HB{i}")
            dcm_HB = _sym_mat(f"dcm_HB{i}")
            for a in range(3):
                par(r_HB[a], lambda d, key=key, i=i, a=a: d[key][i]["r_HB_B"][a])
                for b in range(3):
                    par(dcm_HB[a, b], lambda d, key=key, i=i, a=a, b=b: d[key][i]["dcm_HB"][a][b])
            I_S, I_S_syms = _sym_inertia(f"I_S{i}")
            for sym, (a, b) in zip(I_S_syms, [(0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (2, 0)]):
                par(sym, lambda d, key=key, i=i, a=a, b=b: d[key][i]["I_Sc_S"][a][b])

            H = ReferenceFrame(f"H{i}")
            # orient_explicit(parent, M) sets parent.dcm(child) = M, i.e. H.dcm(B) = M^T; we want
            # H.dcm(B) = dcm_HB (rows: H's unit vectors in B components).  Checked numerically in
            # check_frames().
            H.orient_explicit(B, dcm_HB.T)
            H.set_ang_vel(B, 0)
            S = ReferenceFrame(f"S{i}")
            S.orient_axis(H, H.y, th[i])  # right-handed rotation by theta about h2
            S.set_ang_vel(H, ue[i] * H.y)
            Hp = Point(f"H{i}")
            Hp.set_pos(Bp, vec(B, r_HB))
            Hp.set_vel(N, Bp.vel(N) + (B.ang_vel_in(N) ^ Hp.pos_from(Bp)))
            Sc = Point(f"Sc{i}")
            Sc.set_pos(Hp, -dd * S.x)
            Sc.set_vel(N, Hp.vel(N) + (S.ang_vel_in(N) ^ Sc.pos_from(Hp)))
            panel = RigidBody(f"panel{i}", Sc, S, m,
                              (inertia(S, I_S[0, 0], I_S[1, 1], I_S[2, 2], I_S[0, 1], I_S[1, 2],
                                       I_S[2, 0]), Sc))
            bodies.append(panel)
            hinge_torque = (-kk * th[i] - cc * ue[i]) * H.y
            loads += [(S, hinge_torque), (B, -hinge_torque)]
            springs.append(kk * th[i] ** 2 / 2)
            self.frames[f"H{i}"] = H
            self.frames[f"S{i}"] = S
            self.points[f"Sc{i}"] = Sc

        # ---- linear spring-mass-dampers
        for j in range(n_slosh):
            key = "linear_spring_mass_dampers"
            m = par(sp.Symbol(f"m_P{j}"), lambda d, key=key, j=j: d[key][j]["mass"])
            kk = par(sp.Symbol(f"k_P{j}"), lambda d, key=key, j=j: d[key][j]["k"])
            cc = par(sp.Symbol(f"c_P{j}"), lambda d, key=key, j=j: d[key][j]["c"])
            r_PB = _symvec(f"r_PB{j}")
            p_hat = _symvec(f"p_hat{j}")
            for a in range(3):
                par(r_PB[a], lambda d, key=key, j=j, a=a: d[key][j]["r_PB_B"][a])
                par(p_hat[a], lambda d, key=key, j=j, a=a: d[key][j]["p_hat_B"][a])
            rho, urho = rh[j], ue[n_hinged + j]
            P = Point(f"P{j}")  # equilibrium point, fixed in B
            P.set_pos(Bp, vec(B, r_PB))
            P.set_vel(N, Bp.vel(N) + (B.ang_vel_in(N) ^ P.pos_from(Bp)))
            Pc = Point(f"Pc{j}")
            Pc.set_pos(P, rho * vec(B, p_hat))
            Pc.set_vel(N, P.vel(N) + urho * vec(B, p_hat) + (B.ang_vel_in(N) ^ Pc.pos_from(P)))
            bodies.append(Particle(f"slosh{j}", Pc, m))
            force = (-kk * rho - cc * urho) * vec(B, p_hat)
            loads += [(Pc, force), (P, -force)]  # reaction on the hub along the same line
            springs.append(kk * rho ** 2 / 2)
            self.points[f"Pc{j}"] = Pc

        # ---- kinematic differential equations (MRP kinematics for the attitude)
        kd = hub_frames.kinematic_equations()
        kd += [c.diff(t) - ue[i] for i, c in enumerate(th + rh)]

        kane = KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=kd)
        kane.kanes_equations(bodies, loads)
        self.derive_seconds = time.perf_counter() - t0
        M, f = kane.mass_matrix, kane.forcing

        # ---- energy and momentum (docs/conventions.md), N components
        ke = kinetic_energy(N, *bodies)
        pe = sum(springs, sp.S.Zero)
        H_O = angular_momentum(O, N, *bodies)
        m_tot = sum((b.mass for b in bodies), sp.S.Zero)
        r_CO = sum((b.mass * _cm(b).pos_from(O) for b in bodies), Vector(0)) / m_tot
        v_C = sum((b.mass * _cm(b).vel(N) for b in bodies), Vector(0)) / m_tot
        C = Point("C")
        C.set_pos(O, r_CO)
        C.set_vel(N, v_C)
        H_C = angular_momentum(C, N, *bodies)  # with absolute velocities == relative ones about C
        ke_orb = m_tot * v_C.dot(v_C) / 2

        def ncomp(v):
            return sp.Matrix([express(v, N).dot(e) for e in (N.x, N.y, N.z)])

        H_O_N, H_C_N, r_CN_N = ncomp(H_O), ncomp(H_C), ncomp(r_CO)
        H_orb_N = ncomp(r_CO ^ (m_tot * v_C))
        self.derive_seconds_total = time.perf_counter() - t0

        # ---- replace q(t), u(t) by plain symbols and lambdify to mpmath
        qs = sp.symbols(f"q_0:{len(q)}")
        us = sp.symbols(f"u_0:{len(u)}")
        rep = dict(zip(q, qs))
        rep.update(dict(zip(u, us)))
        outputs = {
            "M": M, "f": f,
            "T": sp.Matrix([ke + pe]),
            "H_N": H_O_N,
            "Trot": sp.Matrix([ke - ke_orb + pe]),
            "Hrot_N": H_C_N,
            "Torb": sp.Matrix([ke_orb]),
            "Horb_N": H_orb_N,
            "mass": sp.Matrix([m_tot]),
            "r_CN_N": r_CN_N,
            "dcm_BN": B.dcm(N),
        }
        self.args = list(qs) + list(us) + [p for p, _ in self.params]
        self._funcs = {}
        for name, expr in (outputs if numeric else {}).items():
            e = sp.Matrix(expr).xreplace(rep)
            leftover = e.atoms(sp.Function) & set(q + u) | {a for a in e.atoms(sp.Derivative)}
            assert not leftover, f"{name}: dynamic symbols left: {leftover}"
            assert not (e.free_symbols - set(self.args)), (name, e.free_symbols - set(self.args))
            self._funcs[name] = sp.lambdify(self.args, e, modules="mpmath", cse=True)
        self.kane = kane
        self.bodies = bodies
        self.setup_seconds = time.perf_counter() - t0

    def arg_values(self, desc):
        """Argument vector (mpmath numbers) for a JSON description (same format oracle_dump reads)."""
        hub = desc["hub"]
        qv = list(hub["r_BN_N"]) + list(hub["sigma_BN"])
        qv += [h["theta"] for h in desc["hinged_rigid_bodies"]]
        qv += [p["rho"] for p in desc["linear_spring_mass_dampers"]]
        uv = list(hub["v_BN_N"]) + list(hub["omega_BN_B"])
        uv += [h["theta_dot"] for h in desc["hinged_rigid_bodies"]]
        uv += [p["rho_dot"] for p in desc["linear_spring_mass_dampers"]]
        vals = qv + uv + [get(desc) for _, get in self.params]
        return [mpmath.mpf(v) for v in vals]

    def evaluate(self, desc):
        """Dict name -> mpmath matrix at the described parameters and state."""
        args = self.arg_values(desc)
        return {name: mpmath.matrix(fn(*args)) for name, fn in self._funcs.items()}


def check_sympy_conventions():
    """Numerically confirm the SymPy conventions this model relies on (see comments above)."""
    N = ReferenceFrame("N")
    B = ReferenceFrame("B")
    a = sp.Rational(3, 10)
    B.orient_axis(N, N.z, a)
    # orient_axis is a right-handed rotation: b1 = cos a n1 + sin a n2; B.dcm(N) rows = b_i in N
    b1 = express(B.x, N)
    assert sp.simplify(b1.dot(N.x) - sp.cos(a)) == 0 and sp.simplify(b1.dot(N.y) - sp.sin(a)) == 0
    assert sp.simplify(B.dcm(N)[0, :] - sp.Matrix([[sp.cos(a), sp.sin(a), 0]])) == sp.zeros(1, 3)
    # quaternion (cos a/2, sin a/2 e3) describes the same rotation
    Q = ReferenceFrame("Q")
    Q.orient_quaternion(N, (sp.cos(a / 2), 0, 0, sp.sin(a / 2)))
    assert sp.simplify(Q.dcm(N) - B.dcm(N)) == sp.zeros(3, 3)
    # orient_explicit(parent, M): parent.dcm(child) == M
    D = ReferenceFrame("D")
    Mx = sp.Matrix([[0, 1, 0], [-1, 0, 0], [0, 0, 1]])
    D.orient_explicit(N, Mx)
    assert N.dcm(D) == Mx and D.dcm(N) == Mx.T
