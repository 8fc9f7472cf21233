// `tubempc walk-qps`: the receding-horizon IS-MPC along the straight walk (straight_walk), every
// step's dense QP written as qp_K.json (the QP exchange format) and walk.csv (k, state, status,
// iterations, solve time, cost): the problems of the QP benchmark.
#pragma once

#include <cstdint>
#include <string>

#include "tubempc/mpc/is_mpc.hpp"

namespace tubempc {

class OutputDirectory;

struct WalkQpsOptions {
  int horizon = 100;
  double delta = 0.01;
  double zmp_tracking_weight = 100.0;  // beta
  double com_height = 0.8;
  IsMpcTail tail = IsMpcTail::kAnticipative;
  std::uint64_t max_memory_bytes = std::uint64_t(2048) << 20;  // the QP files on disk, estimated
  bool IsValid(std::string* why) const;
};

struct WalkQpsSummary {
  long qps = 0, infeasible = 0, fallbacks = 0;
};

// Writes into out's staging folder (the caller commits). Throws ResourceLimitError above the
// memory estimate, InvalidValueError for bad options.
WalkQpsSummary write_walk_qps(const WalkQpsOptions& options, OutputDirectory& out);

}  // namespace tubempc
