#include "plantkit/fitting/curve_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "plantkit/data_formats/enum_names.h"
#include "plantkit/data_formats/json_depth.h"

namespace plantkit {
namespace {

using Json = nlohmann::ordered_json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// All observations in one residual block: Ceres' per-block overhead would
// dominate with one block per point, and a least-squares fit without robust
// loss does not need them separated.
class BatchCost : public ceres::CostFunction {
 public:
  BatchCost(const Model& model,
            const FitData& data,
            int begin,
            int count,
            const std::vector<double>& sqrt_w)
      : model_(model),
        data_(data),
        begin_(begin),
        count_(count),
        sqrt_w_(sqrt_w),
        d_(model.NumInputs()),
        p_(model.NumParameters()) {
    set_num_residuals(count);
    mutable_parameter_block_sizes()->push_back(p_);
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    double* jac = jacobians ? jacobians[0] : nullptr;
    model_.EvaluateMany(count_,
                        data_.x.data() + static_cast<size_t>(begin_) * d_,
                        parameters[0], residuals, jac);
    const double* y = data_.y.data() + begin_;
    if (sqrt_w_.empty()) {
      for (int i = 0; i < count_; ++i) residuals[i] = y[i] - residuals[i];
      if (jac) {
        const size_t m = static_cast<size_t>(count_) * p_;
        for (size_t k = 0; k < m; ++k) jac[k] = -jac[k];
      }
    } else {
      const double* w = sqrt_w_.data() + begin_;
      for (int i = 0; i < count_; ++i) {
        residuals[i] = w[i] * (y[i] - residuals[i]);
        if (jac) {
          for (int j = 0; j < p_; ++j) jac[i * p_ + j] *= -w[i];
        }
      }
    }
    for (int i = 0; i < count_; ++i) {
      if (!std::isfinite(residuals[i])) return false;  // e.g. exp overflow
    }
    return true;
  }

 private:
  const Model& model_;
  const FitData& data_;
  const int begin_, count_;
  const std::vector<double>& sqrt_w_;
  const int d_, p_;
};

double Median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + mid));
  }
  return m;
}

// Regularized incomplete beta I_x(a, b) by Lentz's continued fraction.
double BetaContinuedFraction(double a, double b, double x) {
  const double kTiny = 1e-300;
  double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const int m2 = 2 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-15) break;
  }
  return h;
}

double IncompleteBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
               a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) {
    return front * BetaContinuedFraction(a, b, x) / a;
  }
  return 1.0 - front * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

Json NumberOrNull(double v) { return std::isfinite(v) ? Json(v) : Json(); }

std::string CiKey(double level) {
  std::ostringstream s;
  s << "ci" << std::round(level * 100.0);
  return s.str();
}

std::string Fmt(double v, int digits = 6) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::setprecision(digits) << v;
  return s.str();
}

Json SummaryToJsonObject(const FitSummary& s) {
  Json j;
  j["model"] = s.model;
  j["formula"] = s.formula;
  if (!s.group.empty()) j["group"] = s.group;
  j["x"] = s.x_name;
  j["y"] = s.y_name;
  j["converged"] = s.converged;
  Json params = Json::object(), se = Json::object(), ci = Json::object(),
       units = Json::object();
  for (size_t k = 0; k < s.parameter_names.size(); ++k) {
    const std::string& name = s.parameter_names[k];
    params[name] =
        NumberOrNull(k < s.parameters.size() ? s.parameters[k] : kNaN);
    se[name] = NumberOrNull(k < s.std_errors.size() ? s.std_errors[k] : kNaN);
    if (k < s.confidence_intervals.size()) {
      ci[name] = Json::array({NumberOrNull(s.confidence_intervals[k].first),
                              NumberOrNull(s.confidence_intervals[k].second)});
    } else {
      ci[name] = Json::array({Json(), Json()});
    }
    if (k < s.parameter_units.size()) units[name] = s.parameter_units[k];
  }
  j["params"] = params;
  j["std_errors"] = se;
  j[CiKey(s.confidence_level)] = ci;
  j["confidence_level"] = s.confidence_level;
  j["units"] = units;
  Json corr = Json::array();
  for (int r = 0; r < s.correlation.rows(); ++r) {
    Json row = Json::array();
    for (int c = 0; c < s.correlation.cols(); ++c)
      row.push_back(NumberOrNull(s.correlation(r, c)));
    corr.push_back(row);
  }
  j["correlation"] = corr;
  j["covariance_ok"] = s.covariance_ok;
  if (!s.covariance_message.empty())
    j["covariance_message"] = s.covariance_message;
  j["n"] = s.n;
  j["dof"] = s.dof;
  j["rss"] = NumberOrNull(s.rss);
  j["residual_std_error"] = NumberOrNull(s.residual_std_error);
  j["log_likelihood"] = NumberOrNull(s.log_likelihood);
  j["aic"] = NumberOrNull(s.aic);
  j["bic"] = NumberOrNull(s.bic);
  j["information_criteria"] =
      "R logLik.nls convention: k = p + 1 (residual variance counted)";
  j["r2"] = NumberOrNull(s.r2);
  j["loss"] = ToString(s.loss);
  j["loss_scale"] = NumberOrNull(s.loss_scale);
  j["termination"] = s.termination;
  j["message"] = s.message;
  j["iterations"] = s.iterations;
  return j;
}

}  // namespace

namespace {
// The first name of each value is what ToString writes; the others are
// accepted aliases.
constexpr EnumName<LossType> kLossTypeNames[] = {
    {LossType::kNone, "none"},      {LossType::kNone, "linear"},
    {LossType::kHuber, "huber"},    {LossType::kCauchy, "cauchy"},
    {LossType::kSoftL1, "soft-l1"}, {LossType::kSoftL1, "soft_l1"},
    {LossType::kSoftL1, "softl1"}};
}  // namespace

const char* ToString(LossType type) {
  return NameOf(kLossTypeNames, type, "none");
}

bool FromString(const std::string& name, LossType* type) {
  return ValueOf(kLossTypeNames, name, type);
}

bool FitOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (max_num_iterations < 1)
    return fail("max_num_iterations = " + std::to_string(max_num_iterations) +
                " must be >= 1");
  if (!(function_tolerance >= 0.0))
    return fail("function_tolerance = " + Fmt(function_tolerance) +
                " must be >= 0");
  if (!(gradient_tolerance >= 0.0))
    return fail("gradient_tolerance = " + Fmt(gradient_tolerance) +
                " must be >= 0");
  if (!(parameter_tolerance >= 0.0))
    return fail("parameter_tolerance = " + Fmt(parameter_tolerance) +
                " must be >= 0");
  if (!(confidence_level > 0.0 && confidence_level < 1.0))
    return fail("confidence_level = " + Fmt(confidence_level) +
                " must be in (0, 1)");
  if (!(rank_tolerance > 0.0 && rank_tolerance < 1.0))
    return fail("rank_tolerance = " + Fmt(rank_tolerance) +
                " must be in (0, 1)");
  if (!std::isfinite(loss_scale))
    return fail("loss_scale = " + Fmt(loss_scale) +
                " must be a finite number (<= 0 for automatic)");
  for (size_t k = 0; k < initial_parameters.size(); ++k) {
    if (!std::isfinite(initial_parameters[k]))
      return fail("initial_parameters[" + std::to_string(k) +
                  "] = " + Fmt(initial_parameters[k]) + " must be finite");
  }
  if (!lower_bounds.empty() && !upper_bounds.empty() &&
      lower_bounds.size() == upper_bounds.size()) {
    for (size_t k = 0; k < lower_bounds.size(); ++k) {
      if (!(lower_bounds[k] < upper_bounds[k]))
        return fail("lower_bounds[" + std::to_string(k) + "] = " +
                    Fmt(lower_bounds[k]) + " must be below upper_bounds[" +
                    std::to_string(k) + "] = " + Fmt(upper_bounds[k]));
    }
  }
  return true;
}

double StudentTQuantile(double level, int dof) {
  if (!(level > 0.0 && level < 1.0) || dof < 1) return kNaN;
  // Every fit asks for the same few quantiles.
  thread_local double cached_level = -1.0, cached_value = 0.0;
  thread_local int cached_dof = -1;
  if (level == cached_level && dof == cached_dof) return cached_value;
  // P(|T| <= t) = 1 - I_{dof / (dof + t^2)}(dof / 2, 1 / 2); bisection on t.
  auto coverage = [&](double t) {
    return 1.0 - IncompleteBeta(0.5 * dof, 0.5, dof / (dof + t * t));
  };
  double lo = 0.0, hi = 1.0;
  while (coverage(hi) < level && hi < 1e12) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (coverage(mid) < level ? lo : hi) = mid;
  }
  cached_level = level;
  cached_dof = dof;
  cached_value = 0.5 * (lo + hi);
  return cached_value;
}

FitData SelectRows(const FitData& data,
                   int num_inputs,
                   const std::vector<int>& rows) {
  FitData out;
  out.x_name = data.x_name;
  out.y_name = data.y_name;
  out.x.reserve(rows.size() * num_inputs);
  out.y.reserve(rows.size());
  for (int r : rows) {
    for (int k = 0; k < num_inputs; ++k)
      out.x.push_back(data.x[static_cast<size_t>(r) * num_inputs + k]);
    out.y.push_back(data.y[r]);
    if (!data.weights.empty()) out.weights.push_back(data.weights[r]);
  }
  return out;
}

Status FitDataFromTable(const MeasurementTable& table,
                        const std::string& x,
                        const std::string& y,
                        const std::string& weight,
                        FitData* data) {
  const std::string where = table.source.empty() ? "table" : table.source;
  FitData out;
  out.x_name = x;
  out.y_name = y;
  for (const std::string& c : {x, y}) {
    Status present = table.RequireColumn(c);
    if (!present.ok()) return present;
  }
  if (table.rows.empty())
    return Status::InvalidInput(where + ": no data rows (only a header)");
  Status st = table.NumericColumn(x, &out.x);
  if (!st.ok()) return st;
  st = table.NumericColumn(y, &out.y);
  if (!st.ok()) return st;
  if (!weight.empty()) {
    st = table.NumericColumn(weight, &out.weights);
    if (!st.ok()) return st;
    for (size_t i = 0; i < out.weights.size(); ++i) {
      if (!(out.weights[i] > 0.0))
        return Status::InvalidInput(
            FileLineMessage(where, static_cast<int>(i) + 2,
                            "column '" + weight + "': weight must be > 0"));
    }
  }
  *data = std::move(out);
  return Status::Ok();
}

double FitSummary::Predict(const Model& model, const double* x) const {
  return model.Evaluate(x, parameters.data(), nullptr);
}

namespace {

// True when every value is finite: v * 0 is NaN exactly for NaN and +-inf.
// Four independent sums let the loop vectorize (one long chain of adds
// cannot be reordered without -ffast-math).
bool AllFinite(const double* v, size_t n) {
  double a[4] = {0.0, 0.0, 0.0, 0.0};
  size_t i = 0;
  for (; i + 4 <= n; i += 4)
    for (int k = 0; k < 4; ++k) a[k] += v[i + k] * 0.0;
  for (; i < n; ++i) a[0] += v[i] * 0.0;
  return (a[0] + a[1]) + (a[2] + a[3]) == 0.0;
}

// Weight, shifted sum and shifted sum of squares of y of one rank (integer
// x). The shift (the rank's first y) keeps the within-rank sum of squares
// free of cancellation in one pass. One record per rank, so an update
// touches one cache line.
struct RankSums {
  double sw = 0.0, sd = 0.0, sdd = 0.0, shift = 0.0;
};

// Ranks the collapse accepts: |x| < 1e9, at most min(65536, n / 2) values
// from the lowest to the highest.
constexpr double kMaxRank = 1e9;
constexpr size_t kMaxRankSpan = 65536;

// The rank table of the single pass over the observations: sums[g] belongs
// to rank lo + g.
struct RankTable {
  double lo = 0.0;
  std::vector<RankSums> sums;

  // Widens the table to hold rank r: twice the span from the lowest to the
  // highest rank seen (at least 64 slots, at most max_span), open on the
  // side r lies on. False when r is not an integer in range or the ranks
  // would span more than max_span.
  bool Grow(double r, size_t max_span) {
    if (!(std::abs(r) < kMaxRank) || std::trunc(r) != r) return false;
    size_t a = 0, b = sums.size();  // the filled slots
    while (a < b && sums[a].sw == 0.0) ++a;
    while (b > a && sums[b - 1].sw == 0.0) --b;
    double first = r, last = r;
    if (a < b) {
      first = std::min(r, lo + static_cast<double>(a));
      last = std::max(r, lo + static_cast<double>(b - 1));
    }
    const double max = static_cast<double>(max_span);
    const double need = last - first + 1.0;
    if (need > max) return false;
    const double span = std::min(std::max(2.0 * need, 64.0), max);
    // Kept inside (-1e9, 1e9), so every x the table holds is a rank.
    const double new_lo = a < b && r == first
                              ? std::max(last - span + 1.0, 1.0 - kMaxRank)
                              : first;
    std::vector<RankSums> grown(
        static_cast<size_t>(std::min(span, kMaxRank - new_lo)));
    if (a < b) {
      std::copy(sums.begin() + static_cast<ptrdiff_t>(a),
                sums.begin() + static_cast<ptrdiff_t>(b),
                grown.begin() + static_cast<ptrdiff_t>(
                                    lo + static_cast<double>(a) - new_lo));
    }
    sums.swap(grown);
    lo = new_lo;
    return true;
  }
};

// Table indices of x[0, m) for the rank table [lo, lo + size); true when
// every x is an integer inside it. Two values per instruction with SSE2 (the
// scalar loop does not vectorize: the conversion may trap).
bool IndexBlock(const double* x, size_t m, double lo, double size, int* index) {
  size_t k = 0;
  bool regular = true;
#if defined(__SSE2__)
  const __m128d vlo = _mm_set1_pd(lo), vsize = _mm_set1_pd(size);
  const __m128d zero = _mm_setzero_pd(), half = _mm_set1_pd(0.5);
  __m128d irregular = zero;
  for (; k + 2 <= m; k += 2) {
    const __m128d d = _mm_sub_pd(_mm_loadu_pd(x + k), vlo);
    // Outside (or NaN, +-inf): index 0, flagged by its fraction 0.5.
    const __m128d in =
        _mm_and_pd(_mm_cmpge_pd(d, zero), _mm_cmplt_pd(d, vsize));
    const __m128d c = _mm_or_pd(_mm_and_pd(in, d), _mm_andnot_pd(in, half));
    const __m128i g = _mm_cvttpd_epi32(c);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(index + k), g);
    irregular = _mm_or_pd(irregular, _mm_cmpneq_pd(_mm_cvtepi32_pd(g), d));
  }
  regular = _mm_movemask_pd(irregular) == 0;
#endif
  for (; k < m; ++k) {
    const double d = x[k] - lo;
    const bool in = d >= 0.0 && d < size;  // false for NaN and +-inf
    // Truncation instead of std::floor, a libm call on baseline x86-64.
    index[k] = in ? static_cast<int>(d) : 0;
    regular &= in && static_cast<double>(index[k]) == d;
  }
  return regular;
}

// Adds observations i, i + 1, ... to the rank sums while their x fall
// inside the table [lo, lo + size); returns the index of the first that does
// not (n when all did). Counts x that are not integers and weights that are
// not positive. Blocks of x are checked and turned into table indices first,
// so the loop over the sums has no tests.
template <bool kWeighted>
size_t AddInside(const FitData& data,
                 size_t i,
                 double lo,
                 double size,
                 RankSums* sums,
                 size_t* fractional,
                 size_t* not_positive) {
  const size_t n = data.y.size();
  constexpr size_t kBlock = 256;
  int index[kBlock];
  while (i < n) {
    const size_t block = std::min(kBlock, n - i);
    const double* x = data.x.data() + i;
    const double* y = data.y.data() + i;
    const double* w = kWeighted ? data.weights.data() + i : nullptr;
    size_t m = block;
    if (!IndexBlock(x, block, lo, size, index)) {
      // Only the x before the first one outside the table count.
      m = 0;
      while (m < block && x[m] - lo >= 0.0 && x[m] - lo < size) {
        *fractional += static_cast<double>(index[m]) != x[m] - lo;
        ++m;
      }
    }
    size_t bad = 0;
    for (size_t k = 0; k < m; ++k) {
      RankSums& r = sums[index[k]];
      const double wi = kWeighted ? w[k] : 1.0;
      if (kWeighted) bad += !(wi > 0.0);
      if (r.sw == 0.0) r.shift = y[k];
      const double e = y[k] - r.shift;
      r.sw += wi;
      r.sd += kWeighted ? wi * e : e;
      r.sdd += kWeighted ? wi * e * e : e * e;
    }
    *not_positive += bad;
    i += m;
    if (m < block) break;
  }
  return i;
}

// One pass over x, y (and w) of a one-input fit: the per-rank sums for the
// collapse of repeated x. True when the pass proved the input sound (every
// x an integer of the table, every weight > 0, every sum finite, so every
// y and weight finite: a NaN or infinity stays one through the sums).
// False means nothing: search the input value by value.
template <bool kWeighted>
bool ScanRanks(const FitData& data, size_t max_span, RankTable* table) {
  const size_t n = data.y.size();
  size_t fractional = 0, not_positive = 0;
  for (size_t i = 0; i < n;) {
    i = AddInside<kWeighted>(data, i, table->lo,
                             static_cast<double>(table->sums.size()),
                             table->sums.data(), &fractional, &not_positive);
    if (i < n && !table->Grow(data.x[i], max_span)) return false;
  }
  if (fractional > 0 || not_positive > 0) return false;
  for (const RankSums& r : table->sums) {
    if (!std::isfinite(r.sw) || !std::isfinite(r.sd) || !std::isfinite(r.sdd))
      return false;  // a value that is not finite, or an overflow
  }
  return true;
}

// Repeated x of a one-input fit collapsed into weighted means (out) and the
// sum of squares within the ranks. *input_finite is true when the pass
// proved x, y and the weights sound, also when the ranks are too few
// repeated to collapse.
bool CollapseRanks(const FitData& data,
                   int num_inputs,
                   bool* input_finite,
                   FitData* out,
                   double* within_ss) {
  *input_finite = false;
  const size_t n = data.y.size();
  if (num_inputs != 1 || n < 8 || data.x.size() != n ||
      (!data.weights.empty() && data.weights.size() != n))
    return false;
  const size_t max_span = std::min(kMaxRankSpan, n / 2);
  RankTable table;
  const bool sound = data.weights.empty()
                         ? ScanRanks<false>(data, max_span, &table)
                         : ScanRanks<true>(data, max_span, &table);
  if (!sound) return false;
  *input_finite = true;
  int groups = 0;
  for (const RankSums& r : table.sums) groups += r.sw > 0.0;
  if (2 * static_cast<size_t>(groups) > n) return false;
  double within = 0.0;
  out->x.clear();
  out->y.clear();
  out->weights.clear();
  out->x_name = data.x_name;
  out->y_name = data.y_name;
  out->x.reserve(groups);
  out->y.reserve(groups);
  out->weights.reserve(groups);
  for (size_t g = 0; g < table.sums.size(); ++g) {
    const RankSums& r = table.sums[g];
    if (r.sw > 0.0) {
      const double d = r.sd / r.sw;
      within += std::max(0.0, r.sdd - d * r.sd);
      out->x.push_back(table.lo + static_cast<double>(g));
      out->y.push_back(r.shift + d);
      out->weights.push_back(r.sw);
    }
  }
  if (!std::isfinite(within)) return false;  // overflow: fit point by point
  *within_ss = within;
  return true;
}

// The observations the solver sees: the data, or its repeated x collapsed
// into weighted means (step 1), with sqrt of the weights.
struct WorkingData {
  const Model& model;
  const FitData& data;  // as given
  FitData collapsed;
  bool use_collapsed = false;
  double within_ss = 0.0;  // sum of squares inside the collapsed groups
  std::vector<double> sqrt_w;
  int p = 0;

  WorkingData(const Model& m, const FitData& d, int num_parameters)
      : model(m), data(d), p(num_parameters) {}
  const FitData& wd() const { return use_collapsed ? collapsed : data; }
  int nw() const { return static_cast<int>(wd().y.size()); }

  // r = sqrt(w) (y - f(x; params)), jac = sqrt(w) df/dp (n x p).
  void Residuals(const std::vector<double>& params,
                 std::vector<double>* r,
                 Eigen::MatrixXd* jac) const {
    const FitData& w = wd();
    const int n = nw();
    r->resize(n);
    std::vector<double> j_rowmajor;
    if (jac) j_rowmajor.resize(static_cast<size_t>(n) * p);
    model.EvaluateMany(n, w.x.data(), params.data(), r->data(),
                       jac ? j_rowmajor.data() : nullptr);
    for (int i = 0; i < n; ++i) {
      const double sw = sqrt_w.empty() ? 1.0 : sqrt_w[i];
      (*r)[i] = sw * (w.y[i] - (*r)[i]);
    }
    if (jac) {
      *jac =
          Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                                   Eigen::RowMajor>>(j_rowmajor.data(), n, p);
      if (!sqrt_w.empty())
        *jac =
            Eigen::Map<const Eigen::VectorXd>(sqrt_w.data(), n).asDiagonal() *
            *jac;
    }
  }
};

// Step 1: the data and options can be fitted at all (counts, finite values,
// positive weights, bound sizes). With plain least squares on one input the
// same single pass over the data also collapses repeated x (step 3): sum w
// (y - f)^2 = sum_g W_g (ybar_g - f(x_g))^2 + sum w (y - ybar_g)^2 exactly,
// so the solver sees a few dozen points whatever n is. Not with a robust
// loss (it acts per point).
Status CheckFitInput(const Model& model,
                     int p,
                     const FitData& data,
                     const FitOptions& options,
                     WorkingData* w) {
  std::string error;
  if (!options.IsValid(&error))
    return Status::InvalidInput("fit options: " + error);
  const int d = model.NumInputs();
  const int n = static_cast<int>(data.y.size());
  if (data.x.size() != static_cast<size_t>(n) * d) {
    return Status::InvalidInput("fit data: " + std::to_string(data.x.size()) +
                                " x values for " + std::to_string(n) +
                                " observations of " + std::to_string(d) +
                                " inputs");
  }
  if (n < p + 1) {
    return Status::InvalidInput(
        "model '" + model.Name() + "' has " + std::to_string(p) +
        " parameters and needs at least " + std::to_string(p + 1) +
        " observations, got " + std::to_string(n));
  }
  // Ranks collapsed in one pass prove the values sound; otherwise one
  // vectorized probe per column, and the row-by-row search only when
  // something is wrong.
  bool sound = false;
  if (options.loss == LossType::kNone) {
    w->use_collapsed =
        CollapseRanks(data, d, &sound, &w->collapsed, &w->within_ss);
  }
  if (!sound && (!AllFinite(data.x.data(), data.x.size()) ||
                 !AllFinite(data.y.data(), data.y.size()))) {
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < d; ++k) {
        if (!std::isfinite(data.x[static_cast<size_t>(i) * d + k]))
          return Status::InvalidInput("observation " + std::to_string(i + 1) +
                                      ": " + data.x_name + " is not finite");
      }
      if (!std::isfinite(data.y[i]))
        return Status::InvalidInput("observation " + std::to_string(i + 1) +
                                    ": " + data.y_name + " is not finite");
    }
  }
  if (!data.weights.empty()) {
    if (data.weights.size() != static_cast<size_t>(n))
      return Status::InvalidInput(
          "fit data: " + std::to_string(data.weights.size()) + " weights for " +
          std::to_string(n) + " observations");
    for (int i = 0; i < n && !sound; ++i) {
      if (!(data.weights[i] > 0.0) || !std::isfinite(data.weights[i]))
        return Status::InvalidInput("observation " + std::to_string(i + 1) +
                                    ": weight must be positive and finite");
    }
  }
  for (const auto* b : {&options.lower_bounds, &options.upper_bounds}) {
    if (!b->empty() && b->size() != static_cast<size_t>(p))
      return Status::InvalidInput("fit options: bounds need " +
                                  std::to_string(p) + " values, got " +
                                  std::to_string(b->size()));
  }
  return Status::Ok();
}

// Step 2: the summary's description of the problem.
FitSummary NewSummary(const Model& model,
                      const std::vector<ParameterInfo>& info,
                      const FitData& data,
                      const FitOptions& options) {
  FitSummary s;
  s.model = model.Name();
  s.formula = model.Formula();
  s.x_name = data.x_name;
  s.y_name = data.y_name;
  for (const ParameterInfo& pi : info) {
    s.parameter_names.push_back(pi.name);
    s.parameter_units.push_back(pi.unit);
  }
  s.n = static_cast<int>(data.y.size());
  s.num_parameters = static_cast<int>(info.size());
  s.dof = s.n - s.num_parameters;
  s.confidence_level = options.confidence_level;
  s.loss = options.loss;
  return s;
}

// Step 3: square roots of the working data's weights (the collapse of
// repeated x happened in step 1).
void PrepareWorkingData(WorkingData* w) {
  const FitData& wd = w->wd();
  if (!wd.weights.empty()) {
    w->sqrt_w.resize(wd.weights.size());
    for (size_t i = 0; i < wd.weights.size(); ++i)
      w->sqrt_w[i] = std::sqrt(wd.weights[i]);
  }
}

// Step 4: starting values, from the options or the model, clamped inside
// the bounds (Ceres requires a feasible start).
Status StartingValues(const WorkingData& w,
                      const FitOptions& options,
                      std::vector<double>* start) {
  *start = options.initial_parameters;
  std::string error;
  if (start->empty()) {
    if (!w.model.InitialGuess(w.wd().x, w.wd().y, start, &error))
      return Status::InvalidInput("model '" + w.model.Name() +
                                  "': no starting values: " + error);
  } else if (start->size() != static_cast<size_t>(w.p)) {
    return Status::InvalidInput("fit options: initial_parameters needs " +
                                std::to_string(w.p) + " values, got " +
                                std::to_string(start->size()));
  }
  for (int k = 0; k < w.p; ++k) {
    if (!options.lower_bounds.empty() && (*start)[k] < options.lower_bounds[k])
      (*start)[k] = options.lower_bounds[k];
    if (!options.upper_bounds.empty() && (*start)[k] > options.upper_bounds[k])
      (*start)[k] = options.upper_bounds[k];
  }
  return Status::Ok();
}

// 1.345 x the robust residual scale (1.4826 MAD) of r; may be 0 or NaN.
double AutomaticLossScale(const std::vector<double>& r) {
  std::vector<double> a(r.size());
  for (size_t i = 0; i < r.size(); ++i) a[i] = std::abs(r[i]);
  return 1.345 * 1.4826 * Median(a);
}

bool HasFiniteBound(const FitOptions& options) {
  for (const auto* b : {&options.lower_bounds, &options.upper_bounds})
    for (double v : *b)
      if (std::isfinite(v)) return true;
  return false;
}

// Step 5a: a law linear in its parameters, plain least squares, no bounds:
// the minimum of |sqrt(w) (y - J p)|^2 in one Householder QR of the design
// matrix J (its Jacobian, the same at every p). Fills parameters, costs and
// the solver fields as Ceres would.
void SolveLinear(const WorkingData& w,
                 const std::vector<double>& start,
                 FitSummary* s) {
  std::vector<double> r;
  Eigen::MatrixXd jac;
  w.Residuals(start, &r, &jac);
  const Eigen::Map<const Eigen::VectorXd> r0(r.data(), r.size());
  s->initial_cost = 0.5 * r0.squaredNorm();
  // r(start) = sqrt(w) y - J start, so the step from start solves J dp = r0;
  // solving for the step keeps the start's digits where it is already right.
  const Eigen::VectorXd dp = jac.colPivHouseholderQr().solve(r0);
  std::vector<double> params = start;
  for (int k = 0; k < w.p; ++k) params[k] += dp[k];
  w.Residuals(params, &r, nullptr);
  double cost = 0.0;
  for (double v : r) cost += v * v;
  s->parameters = params;
  s->final_cost = 0.5 * cost;
  s->iterations = 0;
  s->termination = "CONVERGENCE";
  s->message =
      "linear in its parameters: solved directly (Householder QR of the "
      "design matrix)";
  s->converged = dp.allFinite() && std::isfinite(cost);
}

// Step 5b: Levenberg-Marquardt with Ceres (dense QR), one residual block for
// plain least squares, one per point with a robust loss.
void SolveWithCeres(const WorkingData& w,
                    const FitOptions& options,
                    double loss_scale,
                    const std::vector<double>& start,
                    FitSummary* s) {
  const FitData& wd = w.wd();
  const int nw = w.nw();
  const int p = w.p;
  std::vector<double> params = start;
  ceres::Problem::Options problem_options;
  problem_options.enable_fast_removal = false;
  ceres::Problem problem(problem_options);
  if (options.loss == LossType::kNone) {
    problem.AddResidualBlock(new BatchCost(w.model, wd, 0, nw, w.sqrt_w),
                             nullptr, params.data());
  } else {
    for (int i = 0; i < nw; ++i) {
      ceres::LossFunction* loss = nullptr;
      switch (options.loss) {
        case LossType::kHuber:
          loss = new ceres::HuberLoss(loss_scale);
          break;
        case LossType::kCauchy:
          loss = new ceres::CauchyLoss(loss_scale);
          break;
        case LossType::kSoftL1:
          loss = new ceres::SoftLOneLoss(loss_scale);
          break;
        case LossType::kNone:
          break;
      }
      problem.AddResidualBlock(new BatchCost(w.model, wd, i, 1, w.sqrt_w), loss,
                               params.data());
    }
  }
  for (int k = 0; k < p; ++k) {
    if (!options.lower_bounds.empty() && std::isfinite(options.lower_bounds[k]))
      problem.SetParameterLowerBound(params.data(), k, options.lower_bounds[k]);
    if (!options.upper_bounds.empty() && std::isfinite(options.upper_bounds[k]))
      problem.SetParameterUpperBound(params.data(), k, options.upper_bounds[k]);
  }

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_num_iterations;
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = options.gradient_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.initial_trust_region_radius = 1e4;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  ceres::Solver::Summary cs;
  ceres::Solve(so, &problem, &cs);

  s->parameters = params;
  s->termination = ceres::TerminationTypeToString(cs.termination_type);
  s->message = cs.message;
  s->iterations = static_cast<int>(cs.iterations.size()) - 1;
  s->initial_cost = cs.initial_cost;
  s->final_cost = cs.final_cost;
  s->converged =
      cs.termination_type == ceres::CONVERGENCE && cs.IsSolutionUsable();
  if (cs.termination_type == ceres::NO_CONVERGENCE) {
    s->message = "did not converge in " + std::to_string(s->iterations) +
                 " iterations: " + cs.message;
  }
}

// Step 6: RSS, residual standard error, R^2, log-likelihood, AIC, BIC at the
// solution from our own evaluation (no loss applied). `r` receives the
// weighted residuals of the working data, `jac` its Jacobian.
void GoodnessOfFit(const WorkingData& w,
                   std::vector<double>* r,
                   Eigen::MatrixXd* jac,
                   FitSummary* s) {
  const FitData& wd = w.wd();
  const int nw = w.nw();
  const int n = s->n;
  const int p = w.p;
  w.Residuals(s->parameters, r, jac);
  double rss = w.within_ss;  // 0 unless repeated x were collapsed
  for (double v : *r) rss += v * v;
  s->rss = rss;
  if (!std::isfinite(rss)) s->converged = false;
  s->residual_std_error = std::sqrt(rss / s->dof);
  // SST about the weighted mean; with collapsed ranks it follows exactly
  // from the group means: SST = within + sum_g W_g (ybar_g - ybar)^2.
  double sum_log_w = 0.0, wsum = 0.0, wy = 0.0;
  for (int i = 0; i < nw; ++i) {
    const double wi = wd.weights.empty() ? 1.0 : wd.weights[i];
    wsum += wi;
    wy += wi * wd.y[i];
  }
  if (!w.data.weights.empty()) {
    for (int i = 0; i < n; ++i) sum_log_w += std::log(w.data.weights[i]);
  }
  const double ybar = wy / wsum;
  double sst = w.within_ss;
  for (int i = 0; i < nw; ++i) {
    const double wi = wd.weights.empty() ? 1.0 : wd.weights[i];
    sst += wi * (wd.y[i] - ybar) * (wd.y[i] - ybar);
  }
  s->r2 = sst > 0.0 ? 1.0 - rss / sst : kNaN;
  s->log_likelihood =
      -0.5 * n * (std::log(2.0 * M_PI) + 1.0 - std::log(n) + std::log(rss)) +
      0.5 * sum_log_w;
  s->aic = -2.0 * s->log_likelihood + 2.0 * (p + 1);
  s->bic = -2.0 * s->log_likelihood + std::log(n) * (p + 1);
}

// Step 7: covariance (J^T J)^-1 s^2 from the SVD of the column-scaled
// Jacobian (scaling keeps badly scaled parameters, NIST Misra1b, Bennett5,
// from looking singular), standard errors, Wald intervals, correlation; a
// rank-deficient Jacobian makes the fit not a result.
void Covariance(const WorkingData& w,
                const FitOptions& options,
                double loss_scale,
                const std::vector<double>& r,
                Eigen::MatrixXd jac,
                FitSummary* s) {
  const FitData& wd = w.wd();
  const int nw = w.nw();
  const int p = w.p;
  const std::vector<double>& params = s->parameters;
  double variance = options.scale_covariance ? s->rss / s->dof : 1.0;
  if (options.loss != LossType::kNone) {
    // Robust fit: rows weighted by rho'(s) as in IRLS; an approximation.
    double wrss = 0.0;
    for (int i = 0; i < nw; ++i) {
      const double sq = r[i] * r[i];
      double rho[3];
      switch (options.loss) {
        case LossType::kHuber:
          ceres::HuberLoss(loss_scale).Evaluate(sq, rho);
          break;
        case LossType::kCauchy:
          ceres::CauchyLoss(loss_scale).Evaluate(sq, rho);
          break;
        case LossType::kSoftL1:
          ceres::SoftLOneLoss(loss_scale).Evaluate(sq, rho);
          break;
        case LossType::kNone:
          rho[1] = 1.0;
          break;
      }
      const double wi = std::max(rho[1], 0.0);
      jac.row(i) *= std::sqrt(wi);
      wrss += wi * sq;
    }
    if (options.scale_covariance) variance = wrss / s->dof;
    s->covariance_message =
        "robust fit: standard errors are approximate (IRLS weights)";
  }
  Eigen::VectorXd col = jac.colwise().norm().transpose();
  std::vector<std::string> degenerate;
  for (int k = 0; k < p; ++k) {
    if (!(col[k] > 0.0) || !std::isfinite(col[k])) {
      degenerate.push_back(s->parameter_names[k]);
      col[k] = 1.0;
    }
  }
  // A parameter whose 100 % change moves the fitted values by less than
  // 1e-10 of the data has no influence (BoxBOD start 1 ends with
  // exp(-b2 x) ~ 0); column scaling alone would hide it.
  double y_norm = 0.0;
  for (int i = 0; i < nw; ++i) {
    const double sw = w.sqrt_w.empty() ? 1.0 : w.sqrt_w[i];
    y_norm += sw * sw * wd.y[i] * wd.y[i];
  }
  y_norm = std::sqrt(y_norm);
  for (int k = 0; k < p; ++k) {
    if (params[k] != 0.0 && degenerate.size() < static_cast<size_t>(p) &&
        col[k] * std::abs(params[k]) < 1e-10 * y_norm &&
        std::find(degenerate.begin(), degenerate.end(),
                  s->parameter_names[k]) == degenerate.end()) {
      degenerate.push_back(s->parameter_names[k]);
    }
  }
  const Eigen::MatrixXd js = jac * col.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd;
  // Fewer (collapsed) observations than parameters: J cannot have rank p.
  bool regular = degenerate.empty() && js.allFinite() && nw >= p;
  if (regular) {
    svd.compute(js, Eigen::ComputeThinV);
    const Eigen::VectorXd& sv = svd.singularValues();
    if (!(sv[p - 1] > options.rank_tolerance * sv[0])) {
      regular = false;
      // The right singular vector of the smallest value names the
      // parameters that cannot be told apart.
      const Eigen::VectorXd v = svd.matrixV().col(p - 1);
      for (int k = 0; k < p; ++k) {
        if (std::abs(v[k]) > 0.3) degenerate.push_back(s->parameter_names[k]);
      }
    }
  }
  s->std_errors.assign(p, kNaN);
  s->confidence_intervals.assign(p, {kNaN, kNaN});
  s->covariance = Eigen::MatrixXd::Constant(p, p, kNaN);
  s->correlation = Eigen::MatrixXd::Constant(p, p, kNaN);
  if (!regular) {
    std::string names;
    for (const std::string& k : degenerate)
      names += (names.empty() ? "" : ", ") + k;
    s->covariance_message = "Jacobian is rank deficient at the solution (" +
                            names + " not identifiable): no covariance";
    if (s->converged) {
      // A flat direction at the end means the point is not a regular
      // minimum (BoxBOD from start 1): not a result.
      s->converged = false;
      s->termination = "RANK_DEFICIENT";
      s->message = s->covariance_message;
    }
    return;
  }
  const Eigen::VectorXd inv_sv2 =
      svd.singularValues().array().square().inverse();
  const Eigen::MatrixXd& v = svd.matrixV();
  Eigen::MatrixXd c = v * inv_sv2.asDiagonal() * v.transpose();
  c = col.cwiseInverse().asDiagonal() * c * col.cwiseInverse().asDiagonal();
  s->covariance = variance * c;
  const double t = StudentTQuantile(options.confidence_level, s->dof);
  for (int k = 0; k < p; ++k) {
    s->std_errors[k] = std::sqrt(s->covariance(k, k));
    s->confidence_intervals[k] = {params[k] - t * s->std_errors[k],
                                  params[k] + t * s->std_errors[k]};
  }
  for (int a = 0; a < p; ++a)
    for (int b = 0; b < p; ++b)
      s->correlation(a, b) = c(a, b) / std::sqrt(c(a, a) * c(b, b));
  s->covariance_ok = true;
  for (int k = 0; k < p; ++k) {
    const bool at_lower =
        !options.lower_bounds.empty() && params[k] == options.lower_bounds[k];
    const bool at_upper =
        !options.upper_bounds.empty() && params[k] == options.upper_bounds[k];
    if (at_lower || at_upper) {
      s->covariance_message += (s->covariance_message.empty() ? "" : "; ") +
                               s->parameter_names[k] +
                               " is at its bound: its standard error ignores "
                               "the bound";
    }
  }
}

// Steps 5-7 from one start and loss scale; `r` receives the residuals at
// the solution.
void SolveAndDescribe(const WorkingData& w,
                      const FitOptions& options,
                      double loss_scale,
                      const std::vector<double>& start,
                      std::vector<double>* r,
                      FitSummary* s) {
  s->initial_parameters = start;
  s->loss_scale = options.loss == LossType::kNone ? 0.0 : loss_scale;
  const bool direct =
      options.direct_linear_solve && w.model.IsLinearInParameters() &&
      options.loss == LossType::kNone && !HasFiniteBound(options);
  if (direct) {
    SolveLinear(w, start, s);
  } else {
    SolveWithCeres(w, options, loss_scale, start, s);
  }
  Eigen::MatrixXd jac;
  GoodnessOfFit(w, r, &jac, s);
  Covariance(w, options, loss_scale, *r, std::move(jac), s);
}

}  // namespace

Status FitCurve(const Model& model,
                const FitData& data,
                const FitOptions& options,
                FitSummary* summary) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<ParameterInfo> info = model.Parameters();
  const int p = static_cast<int>(info.size());
  WorkingData w(model, data, p);
  Status st = CheckFitInput(model, p, data, options, &w);
  if (!st.ok()) return st;
  FitSummary s = NewSummary(model, info, data, options);
  PrepareWorkingData(&w);
  std::vector<double> start;
  st = StartingValues(w, options, &start);
  if (!st.ok()) return st;

  std::vector<double> r;
  double loss_scale = options.loss_scale;
  const bool auto_scale =
      options.loss != LossType::kNone && !(loss_scale > 0.0);
  if (auto_scale) {
    w.Residuals(start, &r, nullptr);
    loss_scale = AutomaticLossScale(r);
    if (!(loss_scale > 0.0) || !std::isfinite(loss_scale)) loss_scale = 1.0;
  }
  SolveAndDescribe(w, options, loss_scale, start, &r, &s);
  if (auto_scale && s.converged) {
    // The automatic scale came from residuals at the start, inflated by the
    // very outliers the loss is for; re-estimate it at the robust solution
    // and solve once more from there (once: this is the last pass).
    const double scale = AutomaticLossScale(r);
    FitSummary second = NewSummary(model, info, data, options);
    std::vector<double> again = s.parameters;
    FitOptions bounded = options;
    bounded.initial_parameters = again;
    if (scale > 0.0 && std::isfinite(scale) &&
        StartingValues(w, bounded, &again).ok()) {
      SolveAndDescribe(w, options, scale, again, &r, &second);
      if (second.converged) {
        second.initial_parameters = s.initial_parameters;
        second.iterations += s.iterations;
        s = std::move(second);
      }
    }
  }
  s.time_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  *summary = std::move(s);
  return Status::Ok();
}

Status FitGroups(const Model& model,
                 const FitData& data,
                 const std::vector<std::string>& group_of_row,
                 const FitOptions& options,
                 GroupedFit* result) {
  if (group_of_row.size() != data.y.size()) {
    return Status::InvalidInput(
        "grouped fit: " + std::to_string(group_of_row.size()) +
        " group labels for " + std::to_string(data.y.size()) + " observations");
  }
  GroupedFit out;
  Status st = FitCurve(model, data, options, &out.pooled);
  if (!st.ok()) return st;
  std::vector<std::string> order;
  std::map<std::string, std::vector<int>> rows;
  for (size_t i = 0; i < group_of_row.size(); ++i) {
    auto& v = rows[group_of_row[i]];
    if (v.empty()) order.push_back(group_of_row[i]);
    v.push_back(static_cast<int>(i));
  }
  for (const std::string& g : order) {
    FitSummary s;
    const FitData sub = SelectRows(data, model.NumInputs(), rows[g]);
    Status gs = FitCurve(model, sub, options, &s);
    if (!gs.ok()) {
      s = FitSummary();
      s.model = model.Name();
      s.formula = model.Formula();
      s.x_name = data.x_name;
      s.y_name = data.y_name;
      s.n = static_cast<int>(rows[g].size());
      for (const ParameterInfo& pi : model.Parameters()) {
        s.parameter_names.push_back(pi.name);
        s.parameter_units.push_back(pi.unit);
      }
      s.num_parameters = model.NumParameters();
      s.converged = false;
      s.termination = "NOT_FITTED";
      s.message = gs.message();
    }
    s.group = g;
    out.groups.push_back(std::move(s));
  }
  *result = std::move(out);
  return Status::Ok();
}

std::string FitSummary::BriefReport() const {
  std::ostringstream o;
  o.imbue(std::locale::classic());
  o << model;
  if (!group.empty()) o << " [" << group << "]";
  o << " n=" << n << ":";
  if (!converged) {
    o << " NOT CONVERGED (" << termination << "): " << message;
    return o.str();
  }
  for (size_t k = 0; k < parameters.size(); ++k)
    o << " " << parameter_names[k] << "=" << Fmt(parameters[k]);
  o << " RSE=" << Fmt(residual_std_error, 4) << " R2=" << Fmt(r2, 4) << " ("
    << termination << ", " << iterations << " iterations)";
  return o.str();
}

std::string FitSummary::FullReport() const {
  std::ostringstream o;
  o.imbue(std::locale::classic());
  o << "Model: " << model << "   " << formula << "\n";
  if (!group.empty()) o << "Group: " << group << "\n";
  o << "Data: " << y_name << " against " << x_name << ", n = " << n
    << ", p = " << num_parameters << ", dof = " << dof << "\n";
  o << "Loss: " << ToString(loss);
  if (loss != LossType::kNone) o << " (scale " << Fmt(loss_scale, 4) << ")";
  o << "\n";
  o << "Solver: Ceres Levenberg-Marquardt, DENSE_QR: " << termination
    << " after " << iterations << " iterations (" << Fmt(time_seconds * 1e3, 3)
    << " ms): " << message << "\n";
  if (!converged) {
    o << "The fit did NOT converge; no result is reported.\n";
    return o.str();
  }
  const int level = static_cast<int>(std::round(confidence_level * 100));
  o << "\n"
    << std::left << std::setw(10) << "parameter" << std::right << std::setw(16)
    << "estimate" << std::setw(14) << "std. error" << std::setw(30)
    << (std::to_string(level) + "% confidence interval") << "\n";
  for (size_t k = 0; k < parameters.size(); ++k) {
    o << std::left << std::setw(10) << parameter_names[k] << std::right
      << std::setw(16) << Fmt(parameters[k], 8) << std::setw(14)
      << Fmt(std_errors[k], 4) << std::setw(14)
      << Fmt(confidence_intervals[k].first, 6) << " .. " << std::left
      << std::setw(12) << Fmt(confidence_intervals[k].second, 6) << std::right
      << "\n";
  }
  if (!covariance_message.empty()) o << "Note: " << covariance_message << "\n";
  if (covariance_ok && num_parameters > 1) {
    o << "\nCorrelation of the estimates:\n";
    for (int a = 0; a < correlation.rows(); ++a) {
      o << "  " << std::left << std::setw(8) << parameter_names[a]
        << std::right;
      for (int b = 0; b <= a; ++b)
        o << std::setw(9) << std::fixed << std::setprecision(4)
          << correlation(a, b) << std::defaultfloat;
      o << "\n";
    }
  }
  o << "\nRSS = " << Fmt(rss, 8)
    << "   residual standard error = " << Fmt(residual_std_error, 6) << " on "
    << dof << " dof\n";
  o << "R2 (1 - RSS/SST) = " << Fmt(r2, 6) << "\n";
  o << "logLik = " << Fmt(log_likelihood, 8) << "   AIC = " << Fmt(aic, 8)
    << "   BIC = " << Fmt(bic, 8) << "   (R convention, k = p + 1)\n";
  return o.str();
}

std::string FitSummary::ToJson() const {
  return SummaryToJsonObject(*this).dump(2);
}

std::string GroupedFitToJson(const GroupedFit& fit) {
  Json j = SummaryToJsonObject(fit.pooled);
  Json groups = Json::object();
  for (const FitSummary& g : fit.groups)
    groups[g.group] = SummaryToJsonObject(g);
  j["groups"] = groups;
  return j.dump(2);
}

Status FitSummaryFromJson(const std::string& json_text,
                          const std::string& source,
                          FitSummary* summary) {
  Status depth = CheckJsonDepth(json_text, source);
  if (!depth.ok()) return depth;
  Json j;
  try {
    j = Json::parse(json_text);
  } catch (const std::exception& e) {
    return Status::InvalidInput(source +
                                ": not JSON: " + JsonErrorText(e.what()));
  }
  if (!j.is_object())
    return Status::InvalidInput(source + ": not a JSON object");
  FitSummary s;
  try {
    if (!j.contains("model") || !j["model"].is_string())
      return Status::InvalidInput(source + ": missing string 'model'");
    s.model = j["model"].get<std::string>();
    if (j.contains("formula") && j["formula"].is_string())
      s.formula = j["formula"].get<std::string>();
    if (j.contains("x") && j["x"].is_string())
      s.x_name = j["x"].get<std::string>();
    if (j.contains("y") && j["y"].is_string())
      s.y_name = j["y"].get<std::string>();
    if (!j.contains("params") || !j["params"].is_object())
      return Status::InvalidInput(source + ": missing object 'params'");
    for (const auto& [name, value] : j["params"].items()) {
      if (!value.is_number())
        return Status::InvalidInput(source + ": params." + name +
                                    " is not a number");
      s.parameter_names.push_back(name);
      s.parameters.push_back(value.get<double>());
    }
    if (j.contains("std_errors") && j["std_errors"].is_object()) {
      for (const std::string& name : s.parameter_names) {
        const auto& v =
            j["std_errors"].contains(name) ? j["std_errors"][name] : Json();
        s.std_errors.push_back(v.is_number() ? v.get<double>() : kNaN);
      }
    }
    if (j.contains("n") && j["n"].is_number_integer()) s.n = j["n"].get<int>();
    if (j.contains("rss") && j["rss"].is_number())
      s.rss = j["rss"].get<double>();
    if (j.contains("converged") && j["converged"].is_boolean())
      s.converged = j["converged"].get<bool>();
    else
      return Status::InvalidInput(source + ": missing boolean 'converged'");
    if (j.contains("residual_std_error") && j["residual_std_error"].is_number())
      s.residual_std_error = j["residual_std_error"].get<double>();
    if (j.contains("r2") && j["r2"].is_number()) s.r2 = j["r2"].get<double>();
  } catch (const std::exception& e) {
    return Status::InvalidInput(source + ": " + JsonErrorText(e.what()));
  }
  s.num_parameters = static_cast<int>(s.parameters.size());
  *summary = std::move(s);
  return Status::Ok();
}

}  // namespace plantkit
