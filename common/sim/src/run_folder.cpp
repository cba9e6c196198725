#include "pivot/sim/run_folder.hpp"

#include <fstream>
#include <stdexcept>

namespace pivot {

RunFolder::RunFolder(std::filesystem::path dir) : dir_(std::move(dir)) { std::filesystem::create_directories(dir_); }

std::string RunFolder::write_summary(const RunStatistics& stats, const RunOutcome& run, double wall_seconds,
                                     const nlohmann::ordered_json& extra) const {
  nlohmann::ordered_json j = stats.summary(run, wall_seconds);
  for (const auto& [key, value] : extra.items()) j[key] = value;
  // Strings from outside (a fall reason, a writer's declared name) are escaped; bytes that are
  // not UTF-8 are replaced rather than refused.
  const std::string text = j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
  std::ofstream f(dir_ / "summary.json");
  if (!(f << text)) throw std::runtime_error("cannot write " + (dir_ / "summary.json").string());
  return text;
}

void RunFolder::write_steps(const std::vector<StepRecord>& steps) const {
  std::ofstream f(dir_ / "steps.csv");
  f << "step,t,xc,yc,lx,ly,period,length,max_abs_u,pivot_x,pivot_y,pivot_z\n";
  for (const StepRecord& s : steps)
    f << s.index << ',' << s.t << ',' << s.xc << ',' << s.yc << ',' << s.lx << ',' << s.ly << ',' << s.period << ',' << s.length << ','
      << s.max_abs_u << ',' << s.pivot.x() << ',' << s.pivot.y() << ',' << s.pivot.z() << '\n';
  if (!f) throw std::runtime_error("cannot write " + (dir_ / "steps.csv").string());
}

}  // namespace pivot
