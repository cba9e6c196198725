#include "pivot/model/robot_scaling.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pivot {

const std::vector<std::string>& robot_scale_parameters() {
  static const std::vector<std::string> names = {"torso_mass", "torso_com_height", "femur_mass",    "femur_length",
                                                 "tibia_mass", "tibia_length",     "hip_half_width"};
  return names;
}

std::vector<RobotScale> parse_robot_scales(const std::string& text) {
  std::vector<RobotScale> out;
  std::stringstream ss(text);
  std::string term;
  while (std::getline(ss, term, ',')) {
    if (term.empty()) continue;
    const auto eq = term.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("'" + term + "': expected name=factor");
    RobotScale s;
    s.parameter = term.substr(0, eq);
    const std::string value = term.substr(eq + 1);
    bool known = false;
    for (const std::string& n : robot_scale_parameters()) known = known || n == s.parameter;
    if (!known) {
      std::string list;
      for (const std::string& n : robot_scale_parameters()) list += (list.empty() ? "" : ", ") + n;
      throw std::invalid_argument("'" + s.parameter + "' is not a scalable parameter (" + list + ")");
    }
    std::size_t used = 0;
    try {
      s.factor = std::stod(value, &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    if (used == 0 || used != value.size() || !std::isfinite(s.factor) || s.factor <= 0 || s.factor > 10)
      throw std::invalid_argument("'" + term + "': the factor must be a number in (0, 10]");
    out.push_back(s);
  }
  return out;
}

RobotParameters scaled(RobotParameters p, const std::vector<RobotScale>& scales) {
  for (const RobotScale& s : scales) {
    const double k = s.factor;
    if (s.parameter == "torso_mass")
      p.torso_mass *= k;
    else if (s.parameter == "torso_com_height")
      p.torso_com_height *= k;
    else if (s.parameter == "femur_mass")
      p.femur_mass *= k;
    else if (s.parameter == "femur_length") {
      p.femur_length *= k;
      p.femur_com *= k;
    } else if (s.parameter == "tibia_mass")
      p.tibia_mass *= k;
    else if (s.parameter == "tibia_length") {
      p.tibia_length *= k;
      p.tibia_com *= k;
    } else if (s.parameter == "hip_half_width")
      p.hip_half_width *= k;
    else
      throw std::invalid_argument("'" + s.parameter + "' is not a scalable parameter");
  }
  p.validate();
  return p;
}

std::string to_string(const std::vector<RobotScale>& scales) {
  std::ostringstream o;
  for (std::size_t i = 0; i < scales.size(); ++i) o << (i ? "," : "") << scales[i].parameter << '=' << scales[i].factor;
  return o.str();
}

}  // namespace pivot
