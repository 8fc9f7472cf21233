// The QP exchange format (JSON, documented in datasets/README.md):
//   {"format": "tubempc-qp", "version": 1, "n": n, "H": [[...]], "f": [...],
//    "E": [[...]], "e": [...], "A": [[...]], "l": [...], "u": [...]}
// with infinite bounds written as the strings "inf" / "-inf". Values round-trip exactly.
#pragma once

#include <string>

#include "tubempc/qp/qp_problem.hpp"

namespace tubempc {

std::string qp_to_json(const QpProblem& qp);
// Throws ScenarioError naming the key on bad content.
QpProblem qp_from_json(const std::string& text);

}  // namespace tubempc
