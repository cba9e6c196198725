#include "pivot/controller/gait_command_line.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

#include "pivot/controller/gait_speed.hpp"

namespace pivot {

std::string gait_command_usage() {
  return "[--speed V] [--z0 M] [--x-star M] [--yc-d M] [--ly-star L] [--ly-minus L] [--lx-d L] [--rho R] [--zs-max M]\n"
         "  (momenta per unit mass, m^2/s; --speed sets --ly-star and --ly-minus for that LIP speed, m/s)";
}

GaitParameters parse_gait_command(const std::vector<std::string>& w, const GaitParameters& in_force, double gravity) {
  if (w.empty()) throw std::invalid_argument("nothing to change (" + gait_command_usage() + ")");
  GaitParameters g = in_force;
  std::optional<double> speed;
  for (std::size_t i = 0; i < w.size(); i += 2) {
    const std::string& opt = w[i];
    if (i + 1 >= w.size()) throw std::invalid_argument(opt + " needs a value");
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(w[i + 1], &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    if (used == 0 || used != w[i + 1].size() || !std::isfinite(v))
      throw std::invalid_argument(opt + ": '" + w[i + 1] + "' is not a number");
    if (opt == "--speed")
      speed = v;
    else if (opt == "--z0")
      g.z0 = v;
    else if (opt == "--x-star")
      g.x_star = v;
    else if (opt == "--yc-d")
      g.yc_d = v;
    else if (opt == "--ly-star")
      g.Ly_star = v;
    else if (opt == "--ly-minus")
      g.Ly_minus = v;
    else if (opt == "--lx-d")
      g.Lx_d = v;
    else if (opt == "--rho")
      g.rho = v;
    else if (opt == "--zs-max")
      g.zs_max = v;
    else
      throw std::invalid_argument("unknown option '" + opt + "' (" + gait_command_usage() + ")");
  }
  if (speed) g = with_lip_speed(g, *speed, gravity);
  g.validate();
  return g;
}

}  // namespace pivot
