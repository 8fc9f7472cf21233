#include "tubempc/report/mann_whitney.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"

namespace tubempc {

namespace {

// Counts f(u) of the arrangements of n1 and n2 values with statistic u = 0..n1 n2: the coefficients
// of the Gaussian binomial [n1 + n2 choose m]_q = prod_{i=1..m} (1 - q^{n+i}) / (1 - q^i),
// m = min(n1, n2), n = max(n1, n2) (the counts are symmetric in the two sizes); O(m^2 n) work.
std::vector<double> exact_counts(int n1, int n2) {
  const int m = std::min(n1, n2), n = std::max(n1, n2), degree = m * n;
  std::vector<double> f(static_cast<size_t>(degree + m + 1), 0.0);  // room for the product before each division
  f[0] = 1.0;
  int top = 0;  // the degree so far
  for (int i = 1; i <= m; ++i) {
    top += n + i;
    for (int k = top; k >= n + i; --k) f[size_t(k)] -= f[size_t(k - n - i)];  // times (1 - q^{n+i})
    for (int k = i; k <= top; ++k) f[size_t(k)] += f[size_t(k - i)];          // divided by (1 - q^i)
    top -= i;
  }
  f.resize(size_t(degree + 1));
  return f;
}

}  // namespace

MannWhitneyResult mann_whitney_u(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || b.empty()) throw InvalidValueError("mann_whitney_u: both samples need at least one value");
  const int n1 = int(a.size()), n2 = int(b.size()), n = n1 + n2;
  std::vector<double> all(a);
  all.insert(all.end(), b.begin(), b.end());
  for (double v : all)
    if (!std::isfinite(v)) throw InvalidValueError("mann_whitney_u: a sample holds " + number_text(v));
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) { return all[size_t(i)] < all[size_t(j)]; });
  std::vector<double> rank(static_cast<size_t>(n));
  double tie_term = 0.0;
  bool ties = false;
  for (int i = 0; i < n;) {
    int j = i;
    while (j + 1 < n && all[size_t(order[size_t(j + 1)])] == all[size_t(order[size_t(i)])]) ++j;
    const double mean_rank = 0.5 * (i + j) + 1.0;  // ranks i + 1 .. j + 1
    for (int k = i; k <= j; ++k) rank[size_t(order[size_t(k)])] = mean_rank;
    const double t = double(j - i + 1);
    tie_term += t * t * t - t;
    ties = ties || j > i;
    i = j + 1;
  }
  double r1 = 0.0;
  for (int i = 0; i < n1; ++i) r1 += rank[size_t(i)];
  MannWhitneyResult r;
  r.u1 = r1 - 0.5 * n1 * (n1 + 1.0);
  const double u = std::max(r.u1, double(n1) * n2 - r.u1);
  r.exact = !(n1 > 8 && n2 > 8) && !ties;
  if (r.exact) {
    const std::vector<double> f = exact_counts(n1, n2);
    const int k = int(std::lround(double(n1) * n2 - u));  // P(U >= u) = P(U <= n1 n2 - u) by symmetry
    double below = 0.0, total = 0.0;
    for (size_t i = 0; i < f.size(); ++i) {
      total += f[i];
      if (int(i) <= k) below += f[i];
    }
    r.p = 2.0 * below / total;
  } else {
    const double s = std::sqrt(double(n1) * n2 / 12.0 * ((n + 1.0) - tie_term / (double(n) * (n - 1.0))));
    const double z = (u - 0.5 * n1 * n2 - 0.5) / s;
    r.p = s > 0 ? std::erfc(z / std::sqrt(2.0)) : 1.0;  // 2 (1 - Phi(z))
  }
  r.p = std::clamp(r.p, 0.0, 1.0);
  return r;
}

}  // namespace tubempc
