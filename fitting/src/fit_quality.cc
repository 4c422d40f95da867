#include "plantkit/fitting/fit_quality.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <locale>
#include <numeric>
#include <set>
#include <sstream>

namespace plantkit {
namespace {

std::string Num(double v, int digits = 3) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::setprecision(digits) << v;
  return s.str();
}

bool ParseInt(const std::string& text, int* value) {
  const auto r =
      std::from_chars(text.data(), text.data() + text.size(), *value);
  return r.ec == std::errc() && r.ptr == text.data() + text.size();
}

}  // namespace

std::string FitPooling::Description() const {
  if (axes < 0 && orders.empty()) return "";
  std::ostringstream out;
  if (axes >= 0) out << axes << (axes == 1 ? " axis" : " axes");
  if (!orders.empty()) {
    out << (axes >= 0 ? " of " : "")
        << (orders.size() == 1 ? "branch order " : "branch orders ");
    for (size_t i = 0; i < orders.size(); ++i) {
      out << (i ? ", " : "") << orders[i];
    }
  }
  out << (group.empty() ? " pooled into one law" : ", one law per " + group);
  return out.str();
}

FitPooling PoolingOfTable(const MeasurementTable& table,
                          const std::string& group_column) {
  FitPooling p;
  p.rows = table.num_rows();
  p.group = group_column;
  const int axis_col = table.ColumnIndex("axis");
  const int order_col = table.ColumnIndex("order");
  std::set<std::string> axes;
  std::set<int> orders;
  for (const auto& row : table.rows) {
    if (axis_col >= 0 && axis_col < static_cast<int>(row.size())) {
      axes.insert(row[axis_col]);
    }
    int o = 0;
    if (order_col >= 0 && order_col < static_cast<int>(row.size()) &&
        ParseInt(row[order_col], &o)) {
      orders.insert(o);
    }
  }
  if (axis_col >= 0) p.axes = static_cast<int>(axes.size());
  p.orders.assign(orders.begin(), orders.end());
  return p;
}

FitQuality AssessFitQuality(const std::vector<double>& x,
                            const std::vector<double>& observed,
                            const std::vector<double>& predicted,
                            double r2,
                            const FitPooling* pooling,
                            const FitQualityOptions& options) {
  FitQuality q;
  q.r2 = r2;
  const size_t n = std::min({x.size(), observed.size(), predicted.size()});
  if (n == 0) return q;
  const double mean =
      std::accumulate(observed.begin(), observed.begin() + n, 0.0) / n;
  double sse = 0.0, sst = 0.0;
  for (size_t i = 0; i < n; ++i) {
    sse += (observed[i] - predicted[i]) * (observed[i] - predicted[i]);
    sst += (observed[i] - mean) * (observed[i] - mean);
  }
  q.ef = sst > 0.0 ? 1.0 - sse / sst : 0.0;

  // Runs of residual signs along x (ties in x keep their input order; zero
  // residuals are skipped).
  std::vector<size_t> idx(n);
  std::iota(idx.begin(), idx.end(), size_t{0});
  std::stable_sort(idx.begin(), idx.end(),
                   [&](size_t a, size_t b) { return x[a] < x[b]; });
  int plus = 0, minus = 0, runs = 0, last = 0;
  for (size_t i : idx) {
    const double r = observed[i] - predicted[i];
    const int sign = r > 0.0 ? 1 : (r < 0.0 ? -1 : 0);
    if (sign == 0) continue;
    (sign > 0 ? plus : minus)++;
    if (sign != last) ++runs;
    last = sign;
  }
  q.runs = runs;
  const double n1 = plus, n2 = minus, m = n1 + n2;
  if (plus > 0 && minus > 0 && m >= 10) {
    const double expected = 2.0 * n1 * n2 / m + 1.0;
    const double var =
        2.0 * n1 * n2 * (2.0 * n1 * n2 - m) / (m * m * (m - 1.0));
    if (var > 0.0) q.runs_z = (runs - expected) / std::sqrt(var);
  }

  const bool low_r2 = std::isfinite(r2) && r2 < options.min_r2;
  const bool low_ef = q.ef < options.min_ef;
  if (low_r2 || low_ef) {
    q.warnings.push_back(
        "Poor fit: R\u00b2 = " + Num(r2) + ", EF = " + Num(q.ef) + " (below " +
        Num(std::min(options.min_r2, options.min_ef)) + "): the law explains " +
        Num(std::max(0.0, 100.0 * q.ef), 2) +
        " % of the variation of the measurements. Do not use it as a "
        "species law without checking the plots.");
  }
  if (q.runs_z < options.max_runs_z) {
    q.warnings.push_back("Patterned residuals: " + std::to_string(runs) +
                         " runs of one sign along x where about " +
                         Num(2.0 * n1 * n2 / m + 1.0, 4) +
                         " are expected by chance (runs "
                         "test z = " +
                         Num(q.runs_z) +
                         "): the law misses the shape of the "
                         "data.");
  }
  q.poor = !q.warnings.empty();
  if (q.poor && pooling) {
    const std::string what = pooling->Description();
    if (!what.empty()) {
      std::string hint = what + ".";
      if (pooling->group.empty() &&
          (pooling->orders.size() > 1 || pooling->axes > 1)) {
        hint += pooling->orders.size() > 1
                    ? " Fit each branch order apart with --group order (or "
                      "one order with --order N)."
                    : " Fit each axis apart with --group axis.";
      }
      q.warnings.push_back(hint);
    }
  }
  return q;
}

}  // namespace plantkit
