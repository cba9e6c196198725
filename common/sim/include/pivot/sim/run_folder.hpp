#pragma once
// A walk's run folder as pivot sim (one process) and pivot walk's monitor (over DDS) both leave
// it: summary.json (nlohmann-json; the run's figures, then the program's own) and steps.csv (one
// row per impact). One writer, so the two wirings' folders read the same (pivot plot, the tests).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pivot/sim/run_statistics.hpp"

namespace pivot {

class RunFolder {
 public:
  explicit RunFolder(std::filesystem::path dir);  // creates the folder
  const std::filesystem::path& path() const { return dir_; }

  // summary.json: stats.summary(run, wall_seconds), then `extra`'s members in their order (a
  // member of the same name replaces the statistics' one). Non-finite numbers are written as
  // null. Returns the text written. Throws std::runtime_error if the file cannot be written.
  std::string write_summary(const RunStatistics& stats, const RunOutcome& run, double wall_seconds,
                            const nlohmann::ordered_json& extra = nlohmann::ordered_json::object()) const;
  // steps.csv: step,t,xc,yc,lx,ly,period,length,max_abs_u,pivot_x,pivot_y,pivot_z.
  void write_steps(const std::vector<StepRecord>& steps) const;

 private:
  std::filesystem::path dir_;
};

}  // namespace pivot
