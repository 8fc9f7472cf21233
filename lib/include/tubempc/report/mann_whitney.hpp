// The two-sided Mann-Whitney U test of two samples a (n1) and b (n2), as Google Benchmark's
// tools/compare.py uses it (through SciPy's mannwhitneyu, method "auto", with continuity correction):
//   ranks r of a ∪ b (ties: their mean rank),  U1 = sum_{i in a} r_i - n1 (n1 + 1) / 2,  U2 = n1 n2 - U1,
//   U = max(U1, U2),
//   exact      (no ties, and n1 <= 8 or n2 <= 8):  p = 2 #{arrangements with U' <= n1 n2 - U} / C(n1 + n2, n1),
//              the counts the coefficients of the Gaussian binomial [n1 + n2 choose n1]_q;
//   asymptotic (otherwise):  z = (U - n1 n2 / 2 - 1/2) / s,
//              s^2 = n1 n2 / 12 ((n + 1) - sum_ties (t^3 - t) / (n (n - 1))),  p = 2 (1 - Phi(z)),
// p clipped to [0, 1].
#pragma once

#include <vector>

namespace tubempc {

struct MannWhitneyResult {
  double u1 = 0.0;     // the statistic of the first sample
  double p = 1.0;      // two-sided
  bool exact = false;  // the exact null distribution (else the normal approximation)
};

// Throws InvalidValueError for an empty sample or a non-finite value.
MannWhitneyResult mann_whitney_u(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace tubempc
