// Logs of a walking robot (CSV with a header; documented in datasets/README.md): time, CoM and
// ZMP on both axes, optionally the CoM velocity. Errors are ScenarioErrors naming the line and
// the column. Non-uniform sampling is accepted (the fit discretises the model per interval);
// gaps (an interval above gap_factor times the median) are reported, and the fit's windows
// and one-step residuals do not span them.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tubempc/io/files.hpp"

namespace tubempc {

struct GaitLogColumns {
  // The header names of each quantity (a column-mapping option maps other names onto them).
  std::string t = "t", com_x = "com_x", com_y = "com_y", zmp_x = "zmp_x", zmp_y = "zmp_y", com_vx = "com_vx",
              com_vy = "com_vy";
  // "quantity=name,quantity=name" (e.g. "t=time,com_x=cx"); ScenarioError on an unknown quantity.
  static GaitLogColumns parse_mapping(const std::string& mapping);
};

struct GaitLog {
  Eigen::VectorXd t;
  Eigen::MatrixXd com, zmp;    // samples x 2 (x, y)
  Eigen::MatrixXd com_velocity;  // samples x 2, or empty when not logged
  bool has_velocity() const { return com_velocity.rows() > 0; }
  Eigen::Index size() const { return t.size(); }
  double median_interval = 0.0;
  std::vector<Eigen::Index> gaps;  // sample k where (t_k, t_{k+1}) is a gap
  std::string to_csv() const;
};

struct GaitLogOptions {
  GaitLogColumns columns;
  double gap_factor = 5.0;
  Eigen::Index min_samples = 10;
  bool IsValid(std::string* why) const {
    if (!(gap_factor > 1)) {
      if (why) *why = "gap_factor must be > 1 (an interval above gap_factor x the median is a gap)";
      return false;
    }
    if (min_samples < 3) {
      if (why) *why = "min_samples must be >= 3";
      return false;
    }
    return true;
  }
};

GaitLog parse_gait_log(const std::string& csv_text, const GaitLogOptions& options = {});
GaitLog load_gait_log(const std::filesystem::path& path, const GaitLogOptions& options = {},
                      std::uintmax_t max_input_bytes = kDefaultMaxInputBytes);

}  // namespace tubempc
