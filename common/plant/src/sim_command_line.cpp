#include "pivot/plant/sim_command_line.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "pivot/model/body_states.hpp"

namespace pivot {
namespace {

double number(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) throw std::invalid_argument(what + ": '" + text + "' is not a finite number");
  return v;
}

Eigen::Vector3d vector3(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) v.push_back(number(item, what));
  if (v.size() != 3 || text.back() == ',') throw std::invalid_argument(what + ": '" + text + "' is not three numbers X,Y,Z");
  return {v[0], v[1], v[2]};
}

int body(const std::string& name) {
  for (int b = 0; b < kNumLinks; ++b)
    if (name == physical_link_name(b)) return b;
  std::string known;
  for (int b = 0; b < kNumLinks; ++b) known += std::string(b ? ", " : "") + physical_link_name(b);
  throw std::invalid_argument("--body: unknown body '" + name + "' (one of " + known + ")");
}

}  // namespace

std::string sim_command_usage() {
  return "push --force X,Y,Z --duration S [--body torso|right_femur|right_tibia|left_femur|left_tibia]\n"
         "pause | resume | reset [INITIAL_STATE] | clock realtime|lockstep";
}

SimControlSample parse_sim_command(const std::vector<std::string>& w) {
  if (w.empty()) throw std::invalid_argument("no command (" + sim_command_usage() + ")");
  SimControlSample c;
  const std::string& cmd = w[0];
  auto no_more = [&](std::size_t n) {
    if (w.size() > n) throw std::invalid_argument(cmd + ": unexpected '" + w[n] + "'");
  };
  if (cmd == "pause" || cmd == "resume") {
    no_more(1);
    c.command = cmd == "pause" ? SimCommand::Pause : SimCommand::Resume;
  } else if (cmd == "reset") {
    no_more(2);
    c.command = SimCommand::Reset;
    if (w.size() == 2) c.initial_state = w[1];
  } else if (cmd == "clock") {
    if (w.size() != 2 || (w[1] != "realtime" && w[1] != "lockstep")) throw std::invalid_argument("clock: realtime or lockstep");
    c.command = SimCommand::SetClock;
    c.lockstep = w[1] == "lockstep";
  } else if (cmd == "push") {
    c.command = SimCommand::Push;
    c.push_body = kPhysTorso;
    bool force = false, duration = false;
    for (std::size_t i = 1; i < w.size(); i += 2) {
      if (i + 1 >= w.size()) throw std::invalid_argument("push: " + w[i] + " needs a value");
      if (w[i] == "--force") {
        c.push_force = vector3(w[i + 1], "--force");
        force = true;
      } else if (w[i] == "--duration") {
        c.push_duration = number(w[i + 1], "--duration");
        if (c.push_duration < 0) throw std::invalid_argument("--duration: must be >= 0 s");
        duration = true;
      } else if (w[i] == "--body") {
        c.push_body = body(w[i + 1]);
      } else {
        throw std::invalid_argument("push: unknown flag '" + w[i] + "'");
      }
    }
    if (!force || !duration) throw std::invalid_argument("push needs --force X,Y,Z and --duration S");
  } else {
    throw std::invalid_argument("unknown command '" + cmd + "' (" + sim_command_usage() + ")");
  }
  return c;
}

}  // namespace pivot
