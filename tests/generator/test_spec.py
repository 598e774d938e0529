"""Rendering from generator/spec.py, on a one-particle model (fast, independent of the real
models): types and signatures, the header it makes compiling and agreeing with common.h, a
renamed output refused, and banners that name files of this repository."""
import re
import shutil
import subprocess
from pathlib import Path

import pytest
import sympy as sp

from generator import codegen, kane, spec
from generator.model import ACTUATOR, ANY, DAMPER, NONNEGATIVE, POSITIVE, Model
from generator.models import rigid_hub

ROOT = Path(__file__).resolve().parents[2]


def slider():
    """A particle on a spring along b1: one coordinate, no use of v_BN_B in its Kane terms."""
    m = Model("test_slider", "test_sliders", "A particle on a spring along b1.")
    mass = m.scalar("mass", POSITIVE, "bead mass, kg")
    k = m.scalar("k", NONNEGATIVE, "spring, N/m")
    x = m.coordinate("x", "position along b1, m")
    m.particle("bead", mass, sp.Matrix([x.q, 0, 0]))
    m.add_potential(k * x.q**2 / 2)
    return m


@pytest.fixture(scope="module")
def files():
    return codegen.generate([("generator/models/rigid_hub.py", rigid_hub.build()),
                             ("tests/generator/test_spec.py", slider())])


def macros():
    return codegen.environment().get_template("macros.j2").module


@pytest.mark.parametrize("shape,text", [
    (spec.Shape(1), "Scalar"), (spec.Shape(3), "Vec3<Scalar>"), (spec.Shape(6, 6), "Mat6<Scalar>"),
    (spec.Shape(3, 6), "Eigen::Matrix<Scalar, 3, 6>"), (spec.Shape(2), "Eigen::Matrix<Scalar, 2, 1>"),
    (spec.Shape(spec.N, 6), "Eigen::Matrix<Scalar, N, 6>")])
def test_types(shape, text):
    assert macros().type(shape) == text


def test_signature_comments_out_unused_inputs():
    fn = next(f for f in spec.FUNCTIONS if f.name == "massProperties")
    assert macros().signature(fn, {spec.N: 2}, frozenset({"q"})) == (
        "static void massProperties(const Params& p, const Coords& /*q*/, const Coords& qDot, "
        "MassProperties<Scalar>* out)")


def test_header_defines_each_function_and_overload_once(files):
    text = files["include/backsub/generated/test_slider.h"]
    defined = re.findall(r"^  static void (\w+)\((.*)\) \{$", text, re.M)
    names = [name for name, _ in defined if not name.startswith("visit")]
    assert sorted(names) == sorted([f.name for f in spec.FUNCTIONS] +
                                   [f.name for f in spec.FUNCTIONS if f.convenience])
    assert ("backSubstitution", "const Params& p, const Coords& q, const Coords& qDot, "
            "const Vec3<Scalar>& omega_BN_B, BackSubTerms<Scalar, 1>* out") in defined
    assert "  static void energyMomentum(const Params& p, const Coords& q, const Coords& qDot, " \
           "const Vec3<Scalar>& v_BN_B, const Vec3<Scalar>& omega_BN_B," in text


def test_common_h_declares_the_spec_fields(files):
    text = files["include/backsub/generated/common.h"]
    for struct in spec.COMMON_STRUCTS:
        body = re.search(rf"struct {struct.name} {{\n(.*?)\n}};", text, re.S).group(1)
        members = re.findall(r"^  \S.* (\w+);", body, re.M)
        assert members == [f.name for f in struct.fields], struct.name


@pytest.mark.skipif(not shutil.which("g++"), reason="needs g++")
def test_rendered_header_compiles_and_runs(files, tmp_path):
    """Declarations, definitions, overloads and common.h's structs agree (the compiler says so),
    and the bead's numbers are the textbook ones: M_qq = m, f_q = -k x + m x omega3^2 at
    omega = (0, 0, omega3), potential k x^2 / 2."""
    for rel, text in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)
    main = tmp_path / "main.cpp"
    main.write_text("""#include <cstdio>
#include "backsub/generated/test_slider.h"
using S = backsub::gen::TestSlider<double>;
int main() {
  S::Params p; p.mass = 2; p.k = 3;
  S::Coords q(0.5), qDot(0.25);
  backsub::gen::Vec3<double> v(0, 0, 0), w(0, 0, 0.5);
  backsub::gen::KaneTerms<double, 1> kt; S::kaneTerms(p, q, qDot, w, &kt);
  backsub::gen::BackSubTerms<double, 1> bs; S::backSubstitution(p, q, qDot, w, &bs);
  backsub::gen::EnergyMomentum<double> em; S::energyMomentum(p, q, qDot, v, w, &em);
  std::printf("%.17g %.17g %.17g %.17g\\n", kt.M_qq(0, 0), kt.f_q(0), em.potentialEnergy, bs.C(1, 0) - bs.B(0, 1));
}
""")
    exe = tmp_path / "main"
    subprocess.run(["g++", "-std=c++17", "-Wall", "-Wextra", "-Werror", f"-I{tmp_path / 'include'}",
                    "-isystem", "/usr/include/eigen3", "-o", str(exe), str(main)], check=True)
    out = [float(v) for v in subprocess.run([str(exe)], check=True, capture_output=True,
                                            text=True).stdout.split()]
    assert out == pytest.approx([2.0, -3 * 0.5 + 2 * 0.5 * 0.25, 3 * 0.25 / 2, 0.0], rel=1e-15, abs=1e-15)


def whirler():
    """A bead on a rod turning about b3 by phi, with a damper and a motor on phi."""
    m = Model("test_whirler", "test_whirlers", "A bead on a rod turning about b3.")
    mass = m.scalar("mass", POSITIVE, "bead mass, kg")
    length = m.scalar("length", POSITIVE, "rod length, m")
    c = m.scalar("c", NONNEGATIVE, "damper, N m s/rad", DAMPER)
    torque = m.scalar("torque", ANY, "motor torque, N m", ACTUATOR)
    phi = m.coordinate("phi", "rod angle about b3, rad")
    m.particle("bead", mass, sp.Matrix([length * sp.cos(phi.q), length * sp.sin(phi.q), 0]))
    m.add_generalized_force(phi, -c * phi.u + torque)
    return m


@pytest.mark.skipif(not shutil.which("g++"), reason="needs g++")
def test_one_sincos_per_angle_and_the_load_powers(tmp_path):
    """Wherever an angle's sine and cosine are both needed they come from one sincos() call (no
    separate sin or cos of it remains), and loadPowers gives the damper's -c phiDot^2 and the
    motor's torque phiDot, compiled and run."""
    files = codegen.generate([("generator/models/rigid_hub.py", rigid_hub.build()),
                              ("tests/generator/test_spec.py", whirler())])
    text = files["include/backsub/generated/test_whirler.h"]
    assert "sincos(Scalar(q(0)))" in text
    assert not re.search(r"[^n](sin|cos)\(q\(0\)\)", text)
    for rel, body in files.items():
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(body)
    main = tmp_path / "main.cpp"
    main.write_text("""#include <cstdio>
#include "backsub/generated/test_whirler.h"
using S = backsub::gen::TestWhirler<double>;
int main() {
  S::Params p; p.mass = 2; p.length = 0.5; p.c = 3; p.torque = 7;
  S::Coords q(0.3), qDot(0.25);
  backsub::gen::LoadPowers<double> lp; S::loadPowers(p, q, qDot, &lp);
  backsub::gen::MassProperties<double> mp; S::massProperties(p, q, qDot, &mp);
  std::printf("%.17g %.17g %.17g %.17g\\n", lp.damperPower, lp.actuatorPower, mp.firstMoment_B(0), mp.firstMoment_B(1));
}
""")
    exe = tmp_path / "main"
    subprocess.run(["g++", "-std=c++17", "-Wall", "-Wextra", "-Werror", f"-I{tmp_path / 'include'}",
                    "-isystem", "/usr/include/eigen3", "-o", str(exe), str(main)], check=True)
    out = [float(v) for v in subprocess.run([str(exe)], check=True, capture_output=True,
                                            text=True).stdout.split()]
    assert out == pytest.approx([-3 * 0.25**2, 7 * 0.25, 2 * 0.5 * 0.955336489125606,
                                 2 * 0.5 * 0.29552020666133955], rel=1e-15)


def test_renamed_output_is_refused():
    model = slider()
    derivation = kane.derive(model)
    derivation.mass_properties["I_b"] = derivation.mass_properties.pop("I_B")
    with pytest.raises(ValueError, match="mass_properties has no I_B"):
        codegen._bodies(model, derivation)


def test_wrong_shape_is_refused():
    model = slider()
    derivation = kane.derive(model)
    derivation.energy_momentum["linearMomentum_B"] = sp.zeros(2, 1)
    with pytest.raises(ValueError, match="linearMomentum_B is 2 x 1"):
        codegen._bodies(model, derivation)


def test_banners_name_files_of_this_repository():
    for path in (ROOT / "generated" / "include").rglob("*.h"):
        text = path.read_text()
        assert str(ROOT) not in text and "/home/" not in text and "/work/" not in text, path
        first = text.splitlines()[0]
        source, template = re.match(r"// Generated by the backsub generator from (.*) with "
                                    r"template (\S+)\.$", first).groups()
        assert (ROOT / template).is_file(), first
        assert (ROOT / source).is_file() or source == "the model files in generator/models/", first
