// scenario_to_mjcf SCENARIO.json [OUT.xml]: the MuJoCo translation of a scenario
// (docs/mujoco-peer.md), checked by compiling it with MuJoCo, on stdout or in OUT.xml.
// Exit codes as the backsub command: 0 success, 2 invalid input or usage, 1 anything else.

#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include <backsub/errors.h>
#include <backsub/scenario.h>

#include "mjcf.h"

namespace {

int fail(int code, const std::string& message) {
  std::cerr << "scenario_to_mjcf: " << message << std::endl;
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3 || std::string(argv[1]) == "--help") {
    std::cerr << "usage: scenario_to_mjcf SCENARIO.json [OUT.xml]\n";
    return argc == 2 && std::string(argv[1]) == "--help" ? 0 : 2;
  }
  try {
    const backsub::Model model = backsub::buildModel(backsub::loadScenario(argv[1]));
    const std::string text = backsub::mujoco_peer::toMjcf(model);
    mj_deleteModel(backsub::mujoco_peer::compileMjcf(text));  // MuJoCo accepts it
    if (argc == 2) {
      std::cout << text;
      std::cout.flush();
      if (!std::cout) return fail(1, "cannot write to standard output");
      return 0;
    }
    const std::string out = argv[2];
    const std::string tmp = out + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      f << text;
      f.close();
      if (!f) {
        std::remove(tmp.c_str());
        return fail(1, out + ": cannot write");
      }
    }
    if (std::rename(tmp.c_str(), out.c_str()) != 0) {
      std::remove(tmp.c_str());
      return fail(1, out + ": cannot write");
    }
    return 0;
  } catch (const backsub::InputError& e) {
    return fail(2, e.what());
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
}
