#include "plantkit/fitting/validation_statistics.h"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

namespace plantkit {
namespace {

nlohmann::ordered_json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v)
                          : nlohmann::ordered_json();
}

}  // namespace

Status ComputeValidationStatistics(const std::vector<double>& observed,
                                   const std::vector<double>& predicted,
                                   ValidationStatistics* stats) {
  if (observed.size() != predicted.size()) {
    return Status::InvalidInput(
        "validation: " + std::to_string(observed.size()) + " observed but " +
        std::to_string(predicted.size()) + " predicted values");
  }
  const int n = static_cast<int>(observed.size());
  if (n < 2) {
    return Status::InvalidInput("validation: need at least 2 points, got " +
                                std::to_string(n));
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(observed[i]) || !std::isfinite(predicted[i])) {
      return Status::InvalidInput("validation: point " + std::to_string(i + 1) +
                                  " is not finite");
    }
  }
  ValidationStatistics s;
  s.n = n;
  double so = 0.0, sp = 0.0;
  for (int i = 0; i < n; ++i) {
    so += observed[i];
    sp += predicted[i];
  }
  const double mo = so / n, mp = sp / n;
  s.mean_observed = mo;
  s.mean_predicted = mp;
  double sse = 0.0, sae = 0.0, se = 0.0, soo = 0.0, spp = 0.0, spo = 0.0,
         dden = 0.0;
  s.squared_errors.resize(n);
  for (int i = 0; i < n; ++i) {
    const double e = predicted[i] - observed[i];
    const double dp = predicted[i] - mp, dobs = observed[i] - mo;
    se += e;
    sse += e * e;
    sae += std::abs(e);
    soo += dobs * dobs;
    spp += dp * dp;
    spo += dp * dobs;
    const double t = std::abs(predicted[i] - mo) + std::abs(dobs);
    dden += t * t;
    s.squared_errors[i] = e * e;
  }
  s.bias = se / n;
  s.msd = sse / n;
  s.rmsd = std::sqrt(s.msd);
  s.rrmse = mo != 0.0 ? 100.0 * s.rmsd / mo : ValidationStatistics::kNaN;
  s.spe = sse;
  s.mae = sae / n;
  const double var_o = soo / n, var_p = spp / n;
  const double sd_o = std::sqrt(var_o), sd_p = std::sqrt(var_p);
  s.sb = (mp - mo) * (mp - mo);
  s.sdsd = (sd_p - sd_o) * (sd_p - sd_o);
  std::string notes;
  if (soo > 0.0) {
    s.ef = 1.0 - sse / soo;
  } else {
    notes += "observations are constant: EF, r, r2 undefined; ";
  }
  if (dden > 0.0) s.d = 1.0 - sse / dden;
  if (soo > 0.0 && spp > 0.0) {
    s.r = spo / std::sqrt(soo * spp);
    s.r2 = s.r * s.r;
    s.lcs = 2.0 * sd_p * sd_o * (1.0 - s.r);
    s.lc = (1.0 - s.r2) * var_o;
  } else {
    // r is undefined, but with one side constant the variation term is
    // exactly the variance of the other: SDSD carries it and LCS is 0.
    s.lcs = 0.0;
    s.lc = var_o;
  }
  if (spp > 0.0) {
    s.slope = spo / spp;
    s.nu = (1.0 - s.slope) * (1.0 - s.slope) * var_p;
  } else {
    notes +=
        "predictions are constant: r, slope, NU undefined (NU = 0, LC = "
        "var(O)); ";
    s.nu = 0.0;
  }
  if (mo == 0.0) notes += "mean observation is 0: RRMSE undefined; ";
  if (!notes.empty()) notes.resize(notes.size() - 2);
  s.notes = notes;
  *stats = std::move(s);
  return Status::Ok();
}

std::string ValidationStatistics::Report() const {
  std::ostringstream o;
  o.imbue(std::locale::classic());
  auto row = [&](const std::string& name, double v, const std::string& what) {
    o << "  " << std::left << std::setw(8) << name << std::right
      << std::setw(16);
    if (std::isfinite(v))
      o << std::setprecision(8) << v;
    else
      o << "n/a";
    o << "   " << what << "\n";
  };
  o << "Validation, n = " << n << " (P predicted, O observed)\n";
  row("mean O", mean_observed, "");
  row("mean P", mean_predicted, "");
  row("Bias", bias, "mean(P - O); > 0: the model over-predicts");
  row("MSD", msd, "mean (P - O)^2");
  row("RMSD", rmsd, "sqrt(MSD)");
  row("RRMSE", rrmse, "100 RMSD / mean O [%]");
  row("SPE", spe, "sum (O - P)^2");
  row("MAE", mae, "mean |P - O|");
  row("EF", ef, "modelling efficiency 1 - SSE/SST");
  row("d", d, "Willmott index of agreement");
  row("r", r, "Pearson correlation");
  row("R2", r2, "r^2");
  o << "MSD decomposition, Kobayashi & Salam (2000):\n";
  row("SB", sb, "squared bias");
  row("SDSD", sdsd, "difference in standard deviations");
  row("LCS", lcs, "lack of correlation weighted by the SDs");
  o << "MSD decomposition, Gauch et al. (2003):\n";
  row("SB", sb, "squared bias");
  row("NU", nu,
      "non-unity slope of O on P (b = " +
          (std::isfinite(slope) ? std::to_string(slope) : "n/a") + ")");
  row("LC", lc, "lack of correlation");
  if (!notes.empty()) o << "Note: " << notes << "\n";
  return o.str();
}

std::string ValidationStatistics::ToJson() const {
  nlohmann::ordered_json j;
  j["n"] = n;
  j["bias"] = NumberOrNull(bias);
  j["msd"] = NumberOrNull(msd);
  j["rmsd"] = NumberOrNull(rmsd);
  j["rrmse"] = NumberOrNull(rrmse);
  j["spe"] = NumberOrNull(spe);
  j["mae"] = NumberOrNull(mae);
  j["ef"] = NumberOrNull(ef);
  j["d"] = NumberOrNull(d);
  j["r"] = NumberOrNull(r);
  j["r2"] = NumberOrNull(r2);
  j["sb"] = NumberOrNull(sb);
  j["sdsd"] = NumberOrNull(sdsd);
  j["lcs"] = NumberOrNull(lcs);
  j["nu"] = NumberOrNull(nu);
  j["lc"] = NumberOrNull(lc);
  j["mean_observed"] = NumberOrNull(mean_observed);
  j["mean_predicted"] = NumberOrNull(mean_predicted);
  j["slope"] = NumberOrNull(slope);
  j["bias_convention"] = "mean(predicted - observed)";
  j["notes"] = notes;
  return j.dump(2);
}

}  // namespace plantkit
