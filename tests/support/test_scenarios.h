#pragma once
// A small valid scenario with two of each effector (so that paths like [1] exist), gravity and
// loads, that the tests mutate into invalid ones.

#include <nlohmann/json.hpp>

namespace backsub::test {

inline nlohmann::json goodScenario() {
  using nlohmann::json;
  json s;
  s["hub"] = {{"mass", 750.0},
              {"r_BcB_B", {0.01, -0.02, 0.03}},
              {"I_Bc_B", {{900, 5, -3}, {5, 800, 2}, {-3, 2, 600}}},
              {"r_BN_N", {7.0e6, 1000.0, -500.0}},
              {"v_BN_N", {1.0, 7546.0, 2.0}},
              {"sigma_BN", {0.1, -0.2, 0.3}},
              {"omega_BN_B", {0.1, -0.1, 0.1}}};
  s["hinged_rigid_bodies"] = json::array();
  s["hinged_rigid_bodies"].push_back({{"mass", 100.0},
                                      {"I_Sc_S", {{100, 0, 0}, {0, 50, 0}, {0, 0, 50}}},
                                      {"d", 1.5},
                                      {"k", 100.0},
                                      {"c", 0.0},
                                      {"r_HB_B", {0.5, 0, 1}},
                                      {"dcm_HB", {{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}}},
                                      {"theta", 0.0873},
                                      {"theta_dot", 0.01}});
  s["hinged_rigid_bodies"].push_back({{"mass", 80.0},
                                      {"I_Sc_S", {{80, 1, 0}, {1, 40, 0}, {0, 0, 45}}},
                                      {"d", 1.2},
                                      {"k", 60.0},
                                      {"c", 0.5},
                                      {"r_HB_B", {-0.5, 0, 1}},
                                      {"dcm_HB", {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
                                      {"theta", -0.05},
                                      {"theta_dot", 0.0}});
  s["linear_spring_mass_dampers"] = json::array();
  s["linear_spring_mass_dampers"].push_back({{"mass", 10.0},
                                             {"k", 100.0},
                                             {"c", 0.0},
                                             {"r_PB_B", {0.1, 0, -0.1}},
                                             {"p_hat_B", {0.6, 0.8, 0.0}},
                                             {"rho", 0.05},
                                             {"rho_dot", 0.0}});
  s["linear_spring_mass_dampers"].push_back({{"mass", 15.0},
                                             {"k", 40.0},
                                             {"c", 0.2},
                                             {"r_PB_B", {-0.2, 0.1, 0.0}},
                                             {"p_hat_B", {0, 0, 1}},
                                             {"rho", -0.02},
                                             {"rho_dot", 0.01}});
  s["external"] = {{"force_B", {0.0, 0.0, 0.0}}, {"torque_B", {0.0, 0.0, 0.0}}};
  s["gravity"] = {{"mu", 3.986004415e14}};
  s["simulation"] = {{"integrator", "rk4"}, {"dt", 0.01}, {"duration", 0.1}, {"output_every", 2}};
  return s;
}

}  // namespace backsub::test
