// Closed loop (control.h) against independent references: the closed loop predicts itself (the
// eigenvalues of A - B K against the frequencies and damping ratios measured in nonlinear runs
// that excite one closed-loop mode each), the energy balance E(t) - E(0) = input work + damper
// work on every effector type with an actuator, the zero-order hold's sample times, the MRP
// difference against the composition of rotation matrices, and the MRP PD law's slews.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/AutoDiff>  // after Eigen/Core, which it needs
#include <backsub/control.h>
#include <backsub/diagnostics.h>
#include <backsub/full_matrix.h>
#include <backsub/integrators.h>
#include <backsub/linearize.h>
#include <backsub/mrp.h>
#include <backsub/scenario.h>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "random_system.h"

namespace backsub {
namespace {

using namespace testsupport;

std::vector<Eigen::Index> attitudeAndRate() {
  return {StateLayout::kAttitude, StateLayout::kAttitude + 1, StateLayout::kAttitude + 2,
          StateLayout::kRate,     StateLayout::kRate + 1,     StateLayout::kRate + 2};
}
std::vector<Eigen::Index> torqueInputs() {
  return {InputLayout::kTorque, InputLayout::kTorque + 1, InputLayout::kTorque + 2};
}

// Least-squares slope and intercept of y over t.
double slope(const std::vector<double>& t, const std::vector<double>& y) {
  const double n = static_cast<double>(t.size());
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    sy += y[i];
    stt += t[i] * t[i];
    sty += t[i] * y[i];
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

// A PD attitude law on torque_B closes the loop of a spacecraft with a panel and a slosh mass.
// Each oscillatory closed-loop mode is excited alone (the state at rest plus a small multiple of
// its eigenvector's real part), the nonlinear spacecraft runs under the sampled controller, and
// the mode's coordinate z(t) = w^T (x(t) - x*) (w its left eigenvector) is fitted with
// log z = log c + lambda t: |lambda| and -Re(lambda)/|lambda| agree with eig(A - B K) to 1e-3.
TEST(Control, ClosedLoopPredictsItsOwnModes) {
  Scenario scenario = loadScenario(std::string(BACKSUB_SOURCE_DIR) + "/scenarios/panel_and_slosh.json");
  const Model model = buildModel(scenario);
  const Eigen::Index n = model.layout().size();
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd K(3, 6);
  K << 400 * Eigen::Matrix3d::Identity(), 150 * Eigen::Matrix3d::Identity();
  LinearStateFeedback feedback(model, attitudeAndRate(), torqueInputs(), K, Eigen::VectorXd::Zero(6),
                               Eigen::VectorXd::Zero(3));
  const LinearModel lin = linearize(model, rest);
  const Eigen::MatrixXd Acl = closedLoopMatrix(lin, feedback);
  // The reference of the attitude rows is independent of closedLoopMatrix: at sigma_RN = 0 the
  // attitude error is sigma_BN itself, so A - B K is the plain product.
  Eigen::MatrixXd Bu(n, 3);
  for (int j = 0; j < 3; ++j) Bu.col(j) = lin.B.col(InputLayout::kTorque + j);
  Eigen::MatrixXd KD = Eigen::MatrixXd::Zero(3, n);
  for (int c = 0; c < 6; ++c) KD.col(attitudeAndRate()[static_cast<std::size_t>(c)]) = K.col(c);
  EXPECT_LE((Acl - (lin.A - Bu * KD)).cwiseAbs().maxCoeff(), 1e-12 * lin.A.cwiseAbs().maxCoeff());

  Eigen::EigenSolver<Eigen::MatrixXd> right(Acl), left(Acl.transpose());
  int tested = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::complex<double> lambda = right.eigenvalues()(k);
    if (!(lambda.imag() > 1e-3)) continue;
    // The left eigenvector of the same eigenvalue.
    Eigen::Index l = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (std::abs(left.eigenvalues()(i) - lambda) < std::abs(left.eigenvalues()(l) - lambda)) l = i;
    }
    const Eigen::VectorXcd v = right.eigenvectors().col(k);
    const Eigen::VectorXcd w = left.eigenvectors().col(l);
    const double amplitude = 1e-5 / v.real().cwiseAbs().maxCoeff();
    Eigen::VectorXd x = rest + amplitude * v.real();

    IntegratorSettings settings;
    settings.dt = 1e-3;
    const double period = 2 * M_PI / lambda.imag();
    const double duration = std::min(2 * period, 3 / std::max(1e-9, -lambda.real()));
    ControlLoop loop;
    loop.controller = &feedback;
    loop.period = settings.dt;  // sampled every step
    Evaluator f(model);
    std::vector<double> ts, logAbs, phase;
    double lastPhase = 0;
    integrate(f, settings, std::ceil(duration / settings.dt) * settings.dt, 10, &x,
              [&](double t, const Eigen::VectorXd& state) {
                const std::complex<double> z = w.transpose() * (state - rest).cast<std::complex<double>>();
                double p = std::arg(z);
                if (!ts.empty()) p += 2 * M_PI * std::round((lastPhase - p) / (2 * M_PI));
                lastPhase = p;
                ts.push_back(t);
                logAbs.push_back(std::log(std::abs(z)));
                phase.push_back(p);
                return true;
              },
              loop);
    const std::complex<double> measured(slope(ts, logAbs), slope(ts, phase));
    const double fExpected = std::abs(lambda), zExpected = -lambda.real() / std::abs(lambda);
    const double fMeasured = std::abs(measured), zMeasured = -measured.real() / std::abs(measured);
    EXPECT_NEAR(fMeasured, fExpected, 1e-3 * fExpected) << "mode " << lambda;
    EXPECT_NEAR(zMeasured, zExpected, 1e-3 * zExpected) << "mode " << lambda;
    ++tested;
  }
  // The attitude modes (three pairs), the panel's and the slosh mass's.
  EXPECT_GE(tested, 4);
}

// A controller that moves every input along its own sine (a smooth, sampled drive).
class SineDrive : public Controller {
 public:
  explicit SineDrive(Eigen::Index m) : amplitude_(m), rate_(m) {
    Rng rng(5);
    for (Eigen::Index i = 0; i < m; ++i) {
      amplitude_(i) = uniform(rng, 0.2, 1.0) * (i < 3 ? 5.0 : 1.0);
      rate_(i) = uniform(rng, 0.5, 3.0);
    }
  }
  void sample(double t, const Eigen::VectorXd&, Eigen::VectorXd* u) override {
    for (Eigen::Index i = 0; i < u->size(); ++i) (*u)(i) = amplitude_(i) * std::sin(rate_(i) * t + 0.3 * i);
    ++samples;
    times.push_back(t);
  }
  long samples = 0;
  std::vector<double> times;

 private:
  Eigen::VectorXd amplitude_, rate_;
};

// Energy balance on every type with an actuator, its damper on, under time-varying inputs:
// E(t) - E(0) = W_inputs(t) + W_dampers(t) to the integrator's accuracy, with both works
// nonzero (so a wrong power, a missing term, would show at their size).
TEST(Control, EnergyBalanceOfClosedLoopRuns) {
  int types = 0;
  forEachEffectorType([&](auto tag) {
    using E = typename decltype(tag)::Effector;
    bool hasActuator = false;
    typename E::Params probe;
    E::visitLoadParams(probe, [&](const char*, gen::ParamRole role, auto&) {
      hasActuator = hasActuator || role == gen::ParamRole::kActuator;
    });
    if (!hasActuator) return;
    ++types;
    for (const auto kind : {IntegratorSettings::Kind::kRK4, IntegratorSettings::Kind::kRKF45}) {
      const Model model = plausibleSpacecraft({{E::kTypeName, 2}}, 21);
      Eigen::VectorXd x = plausibleState(model, 22);
      SineDrive drive(model.inputs().size());
      InputWork work(model);
      ControlLoop loop;
      loop.controller = &drive;
      loop.period = 0.01;
      loop.work = &work;
      IntegratorSettings settings;
      settings.kind = kind;
      settings.dt = kind == IntegratorSettings::Kind::kRK4 ? 1e-3 : 0.05;
      settings.relTol = 1e-12;
      settings.absTol = 1e-13;
      Evaluator f(model);
      const double E0 = diagnostics(model, x).totalEnergy;
      double worst = 0, scale = std::abs(E0);
      integrate(f, settings, 2.0, 10, &x,
                [&](double, const Eigen::VectorXd& state) {
                  const double residual = diagnostics(model, state).totalEnergy - E0 - work.work() - work.damperWork();
                  worst = std::max(worst, std::abs(residual));
                  scale = std::max({scale, std::abs(work.work()), std::abs(work.damperWork())});
                  return true;
                },
                loop);
      EXPECT_GT(std::abs(work.work()), 1e-3 * scale) << E::kTypeName << ": the inputs did no work";
      EXPECT_LT(work.damperWork(), 0) << E::kTypeName << ": the dampers took no energy";
      EXPECT_LE(worst, 1e-9 * scale) << E::kTypeName << " (" << integratorName(kind) << "): E - E0 - W off by "
                                     << worst << " of " << scale;
      EXPECT_EQ(drive.samples, 201) << E::kTypeName;  // t = 0, 0.01, ..., 2
    }
  });
  EXPECT_EQ(types, 4);  // spinning bodies (one and two axes), translating bodies, VSCMGs
}

// InputWork's powers (each type's generated loadPowers plus the hub's loads on v_BN_B and
// omega_BN_B) against their definition on the whole system's M x = f (full_matrix.h, assembled
// from the Kane terms): the generalized speeds [v_BN_B; omega_BN_B; qDot] dotted with f at u
// minus f at u = 0 (the inputs), and with f minus f of the model with every damper zero.
TEST(Control, LoadPowersAreTheLoadsShareOfTheForcingOnTheSpeeds) {
  forEachEffectorType([&](auto tag) {
    using E = typename decltype(tag)::Effector;
    const Model model = plausibleSpacecraft({{E::kTypeName, 2}}, 41);
    const Model undamped = model.cast<double>([](auto t, std::size_t, auto& params) {
      using Effector = typename decltype(t)::Effector;
      Effector::visitLoadParams(params, [](const char*, gen::ParamRole role, auto& member) {
        if (role == gen::ParamRole::kDamper) member *= 0;
      });
    });
    const Eigen::VectorXd x = plausibleState(model, 42);
    const Eigen::VectorXd u = Eigen::VectorXd::Random(model.inputs().size());
    Eigen::VectorXd speeds(model.layout().numAccelerations());
    speeds.head<3>() = dcmFromMrp(x.segment<3>(StateLayout::kAttitude)) * x.segment<3>(StateLayout::kVelocity);
    speeds.segment<3>(3) = x.segment<3>(StateLayout::kRate);
    for (const CoordinateSlot& c : model.layout().coordinateSlots()) speeds(c.accelerationIndex) = x(c.rateOffset);
    FullMatrixWorkspace ws(model), wsUndamped(undamped);
    const auto forcing = [&](const Model& m, FullMatrixWorkspace& w, const Eigen::VectorXd& inputs) {
      massMatrix(m, w, x, inputs);
      return Eigen::VectorXd(w.f);
    };
    const Eigen::VectorXd f = forcing(model, ws, u);
    const double inputPower = speeds.dot(f - forcing(model, ws, Eigen::VectorXd::Zero(u.size())));
    const double damperPower = speeds.dot(f - forcing(undamped, wsUndamped, u));
    double input = 0, damper = 0;
    InputWork(model).powers(x, u, &input, &damper);
    const double scale = std::abs(speeds.dot(f)) + std::abs(inputPower) + std::abs(damperPower);
    EXPECT_NEAR(input, inputPower, 1e-12 * scale) << E::kTypeName;
    EXPECT_NEAR(damper, damperPower, 1e-12 * scale) << E::kTypeName;
    EXPECT_NE(input, 0) << E::kTypeName;  // the hub's force and torque at least
  });
}

// The hold: RK4 and RKF45 sample exactly at k T, and the inputs in force change only there.
TEST(Control, ZeroOrderHoldSamplesAtThePeriod) {
  const Model model = plausibleSpacecraft(countsOfEach(1), 31);
  for (const auto kind : {IntegratorSettings::Kind::kRK4, IntegratorSettings::Kind::kRKF45}) {
    Eigen::VectorXd x = plausibleState(model, 32);
    SineDrive drive(model.inputs().size());
    ControlLoop loop;
    loop.controller = &drive;
    loop.period = 0.025;
    IntegratorSettings settings;
    settings.kind = kind;
    settings.dt = kind == IntegratorSettings::Kind::kRK4 ? 0.005 : 0.01;  // outputs between samples
    Evaluator f(model);
    std::vector<std::pair<double, Eigen::VectorXd>> held;
    integrate(f, settings, 1.0, 1, &x,
              [&](double t, const Eigen::VectorXd&) {
                held.emplace_back(t, f.inputs());
                return true;
              },
              loop);
    ASSERT_EQ(drive.times.size(), 41u);
    for (std::size_t k = 0; k < drive.times.size(); ++k) {
      EXPECT_NEAR(drive.times[k], 0.025 * static_cast<double>(k), 1e-12) << integratorName(kind);
    }
    // Between two outputs the inputs change exactly when a sample time lies in (t_prev, t].
    for (std::size_t i = 1; i < held.size(); ++i) {
      const double t = held[i].first, previous = held[i - 1].first;
      const bool sampled = std::floor(t / 0.025 + 1e-9) > std::floor(previous / 0.025 + 1e-9);
      EXPECT_EQ(held[i].second != held[i - 1].second, sampled) << integratorName(kind) << " at t = " << t;
    }
  }
  // RK4 needs a whole number of steps per period, naming both fields.
  Eigen::VectorXd x = plausibleState(model, 33);
  SineDrive drive(model.inputs().size());
  ControlLoop loop;
  loop.controller = &drive;
  loop.period = 0.0125;
  IntegratorSettings settings;
  settings.dt = 0.005;
  Evaluator f(model);
  try {
    integrate(f, settings, 1.0, 1, &x, nullptr, loop);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("control.period"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("simulation.dt"), std::string::npos) << e.what();
  }
}

class NotFinite : public Controller {
 public:
  void sample(double t, const Eigen::VectorXd&, Eigen::VectorXd* u) override {
    if (t > 0.05) (*u)(4) = std::nan("");
  }
};

TEST(Control, ANonFiniteInputStopsTheRunNamingItAndTheTime) {
  const Model model = plausibleSpacecraft(countsOfEach(1), 41);
  Eigen::VectorXd x = plausibleState(model, 42);
  NotFinite bad;
  ControlLoop loop;
  loop.controller = &bad;
  loop.period = 0.02;
  loop.names = model.inputs().names();
  IntegratorSettings settings;
  settings.dt = 0.01;
  Evaluator f(model);
  try {
    integrate(f, settings, 1.0, 1, &x, nullptr, loop);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("torque_B[1]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("t = 0.06"), std::string::npos) << e.what();
  }
}

// sigma_BR against the rotation matrices: C_BR = C_BN C_RN^T.
TEST(Control, MrpDifferenceIsTheRelativeAttitude) {
  Rng rng(51);
  for (int i = 0; i < 200; ++i) {
    const Vec3 b = uniformVector(rng, 1.5), r = uniformVector(rng, 1.5);
    const Vec3 d = mrpDifference<double>(b, r);
    EXPECT_LE(d.norm(), 1.0 + 1e-12);
    const Mat3 expected = dcmFromMrp(b) * dcmFromMrp(r).transpose();
    EXPECT_LE((dcmFromMrp(d) - expected).cwiseAbs().maxCoeff(), 1e-12) << b.transpose() << " / " << r.transpose();
  }
}

// The closed loop's attitude rows take the derivative of sigma_BR by forward-mode autodiff;
// against central differences of the double version, away from the reference.
TEST(Control, MrpDifferenceDerivativeMatchesFiniteDifferences) {
  using AD = Eigen::AutoDiffScalar<Eigen::Vector3d>;
  Rng rng(52);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 b = uniformVector(rng, 0.3), r = uniformVector(rng, 0.3);  // no shadow-set switch
    Eigen::Matrix<AD, 3, 1> bAD, rAD;
    for (int i = 0; i < 3; ++i) {
      bAD(i) = AD(b(i), Eigen::Vector3d::Unit(i));
      rAD(i) = AD(r(i), Eigen::Vector3d::Zero());
    }
    const Eigen::Matrix<AD, 3, 1> d = mrpDifference<AD>(bAD, rAD);
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      const Vec3 step = h * Vec3::Unit(j);
      const Vec3 column = (mrpDifference<double>(b + step, r) - mrpDifference<double>(b - step, r)) / (2 * h);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(d(i).derivatives()(j), column(i), 1e-7) << "trial " << trial;
    }
  }
}

// MRP PD slews a hub with panels to a reference 30 degrees away, commanding torque_B or four
// reaction wheels (spinning bodies); at the end the attitude is the reference's and the wheels'
// torques reproduce the commanded torque (-G u = L).
TEST(Control, MrpPdSlewsToTheReference) {
  const double angle = 30 * M_PI / 180;
  const Vec3 axis = Vec3(1, 2, 2) / 3;
  const Vec3 sigma_RN = axis * std::tan(angle / 4);
  for (const bool wheels : {false, true}) {
    Model model(plausibleHubParams());
    std::vector<Eigen::Index> inputs = torqueInputs();
    if (wheels) {
      inputs.clear();
      const Vec3 spin[4] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1).normalized()};
      for (const Vec3& s : spin) {
        gen::SpinningBody<double>::Params p;
        p.mass = 5;
        p.I_Sc_S = Eigen::Vector3d(0.06, 0.06, 0.1).asDiagonal();
        p.dcm_MB = Eigen::Quaterniond::FromTwoVectors(s, Vec3::UnitZ()).toRotationMatrix();
        p.r_MB_B = 0.5 * s;
        const std::size_t i = model.add<gen::SpinningBody>(p);
        inputs.push_back(model.inputs().offset(detail::blockOf<gen::SpinningBody>(), i));
      }
    }
    MrpPd pd(model, 50, 300, sigma_RN, Vec3::Zero(), inputs);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(model.layout().size());
    Eigen::VectorXd u = model.inputDefaults();
    pd.sample(0, x, &u);
    if (wheels) {
      Vec3 hubTorque = Vec3::Zero();
      for (std::size_t j = 0; j < inputs.size(); ++j) {
        hubTorque -= u(inputs[j]) * model.effectors<gen::SpinningBody>()[j].dcm_MB.row(2).transpose();
      }
      EXPECT_LE((hubTorque - pd.torque(0, x)).norm(), 1e-12 * pd.torque(0, x).norm());
    }
    ControlLoop loop;
    loop.controller = &pd;
    loop.period = 0.1;
    IntegratorSettings settings;
    settings.dt = 0.01;
    Evaluator f(model);
    integrate(f, settings, 400, 1000, &x, nullptr, loop);
    const Vec3 err = mrpDifference<double>(x.segment<3>(StateLayout::kAttitude), sigma_RN);
    EXPECT_LE(err.norm(), 1e-5) << (wheels ? "wheels" : "torque_B");
    EXPECT_LE(x.segment<3>(StateLayout::kRate).norm(), 1e-5) << (wheels ? "wheels" : "torque_B");
  }
}

// A reference turning at a constant rate: after the transient the hub turns with it, its
// attitude the reference's at that time and its rate the reference's (in N components).
TEST(Control, MrpPdTracksATurningReference) {
  Model model(plausibleHubParams());
  const Vec3 omega_RN_N(0.002, -0.001, 0.004);
  MrpPd pd(model, 50, 300, Vec3::Zero(), omega_RN_N, torqueInputs());
  ControlLoop loop;
  loop.controller = &pd;
  loop.period = 0.1;
  IntegratorSettings settings;
  settings.dt = 0.01;
  Evaluator f(model);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model.layout().size());
  const double T = 400;
  integrate(f, settings, T, 1000, &x, nullptr, loop);
  const Vec3 sigma_BN = x.segment<3>(StateLayout::kAttitude);
  EXPECT_LE(pointingErrorDeg(sigma_BN, turningReference(Vec3::Zero(), omega_RN_N, T)), 1e-4);
  const Vec3 omega_BN_N = dcmFromMrp(sigma_BN).transpose() * x.segment<3>(StateLayout::kRate);
  EXPECT_LE((omega_BN_N - omega_RN_N).norm(), 1e-6 * omega_RN_N.norm() + 1e-9);
  // The reference itself: R turned by phi = |w| T about e = w / |w| has the direction cosine
  // matrix C_RN = cos(phi) I + (1 - cos(phi)) e e^T - sin(phi) [e~], the principal rotation.
  const double phi = omega_RN_N.norm() * T;
  const Vec3 e = omega_RN_N.normalized();
  Mat3 tilde;
  tilde << 0, -e(2), e(1), e(2), 0, -e(0), -e(1), e(0), 0;
  const Mat3 expected = std::cos(phi) * Mat3::Identity() + (1 - std::cos(phi)) * e * e.transpose() - std::sin(phi) * tilde;
  EXPECT_LE((dcmFromMrp(turningReference(Vec3::Zero(), omega_RN_N, T)) - expected).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace backsub
