#include "plantkit/fitting/fit_report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <locale>
#include <ostream>
#include <sstream>

#include "plantkit/data_formats/atomic_file.h"

namespace plantkit {
namespace {

std::string Num(double v, int digits = 5) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << std::setprecision(digits) << v;
  return s.str();
}

std::string Esc(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

// "Nice" tick positions covering [lo, hi].
std::vector<double> Ticks(double lo, double hi, int target = 6) {
  std::vector<double> t;
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return t;
}

// A scatter/line chart drawn as inline SVG.
class Chart {
 public:
  Chart(double x0, double x1, double y0, double y1) {
    if (!(x1 > x0)) {
      x0 -= 1;
      x1 += 1;
    }
    if (!(y1 > y0)) {
      y0 -= 1;
      y1 += 1;
    }
    const double px = 0.04 * (x1 - x0), py = 0.06 * (y1 - y0);
    x0_ = x0 - px;
    x1_ = x1 + px;
    y0_ = y0 - py;
    y1_ = y1 + py;
  }
  double X(double x) const { return kLeft + (x - x0_) / (x1_ - x0_) * kPlotW; }
  double Y(double y) const { return kTop + (y1_ - y) / (y1_ - y0_) * kPlotH; }
  void Points(const std::vector<double>& x,
              const std::vector<double>& y,
              const std::string& css_class) {
    for (size_t i = 0; i < x.size(); ++i)
      body_ << "<circle class=\"" << css_class << "\" cx=\"" << Num(X(x[i]), 6)
            << "\" cy=\"" << Num(Y(y[i]), 6) << "\" r=\"2.6\"/>";
  }
  void Line(const std::vector<double>& x,
            const std::vector<double>& y,
            const std::string& css_class) {
    body_ << "<polyline class=\"" << css_class << "\" points=\"";
    for (size_t i = 0; i < x.size(); ++i)
      body_ << Num(X(x[i]), 6) << "," << Num(Y(y[i]), 6) << " ";
    body_ << "\"/>";
  }
  void Band(const std::vector<double>& x,
            const std::vector<double>& lo,
            const std::vector<double>& hi) {
    body_ << "<polygon class=\"band\" points=\"";
    for (size_t i = 0; i < x.size(); ++i)
      body_ << Num(X(x[i]), 6) << "," << Num(Y(hi[i]), 6) << " ";
    for (size_t i = x.size(); i-- > 0;)
      body_ << Num(X(x[i]), 6) << "," << Num(Y(lo[i]), 6) << " ";
    body_ << "\"/>";
  }
  std::string Svg(const std::string& xlabel,
                  const std::string& ylabel,
                  const std::string& aria) const {
    std::ostringstream o;
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << kW << " "
      << kH << "\" role=\"img\" aria-label=\"" << Esc(aria) << "\">";
    o << "<rect class=\"frame\" x=\"" << kLeft << "\" y=\"" << kTop
      << "\" width=\"" << kPlotW << "\" height=\"" << kPlotH << "\"/>";
    for (double t : Ticks(x0_, x1_)) {
      o << "<line class=\"grid\" x1=\"" << Num(X(t), 6) << "\" x2=\""
        << Num(X(t), 6) << "\" y1=\"" << kTop << "\" y2=\"" << kTop + kPlotH
        << "\"/>"
        << "<text class=\"tick\" x=\"" << Num(X(t), 6) << "\" y=\""
        << kTop + kPlotH + 16 << "\" text-anchor=\"middle\">" << Num(t, 4)
        << "</text>";
    }
    for (double t : Ticks(y0_, y1_)) {
      o << "<line class=\"grid\" y1=\"" << Num(Y(t), 6) << "\" y2=\""
        << Num(Y(t), 6) << "\" x1=\"" << kLeft << "\" x2=\"" << kLeft + kPlotW
        << "\"/>"
        << "<text class=\"tick\" x=\"" << kLeft - 6 << "\" y=\""
        << Num(Y(t) + 4, 6) << "\" text-anchor=\"end\">" << Num(t, 4)
        << "</text>";
    }
    o << "<g clip-path=\"none\">" << body_.str() << "</g>";
    o << "<text class=\"label\" x=\"" << kLeft + kPlotW / 2 << "\" y=\""
      << kH - 6 << "\" text-anchor=\"middle\">" << Esc(xlabel) << "</text>";
    o << "<text class=\"label\" transform=\"translate(16," << kTop + kPlotH / 2
      << ") rotate(-90)\" text-anchor=\"middle\">" << Esc(ylabel) << "</text>";
    o << "</svg>";
    return o.str();
  }
  double y0() const { return y0_; }
  double y1() const { return y1_; }
  double x0() const { return x0_; }
  double x1() const { return x1_; }

 private:
  static constexpr int kW = 560, kH = 360, kLeft = 64, kTop = 14, kPlotW = 480,
                       kPlotH = 300;
  double x0_, x1_, y0_, y1_;
  std::ostringstream body_;
};

std::string Unit(const std::string& unit, const FitReportOptions& o) {
  std::string u = unit;
  const std::string yu = o.y_unit.empty() ? "y units" : o.y_unit;
  for (auto [from, to] :
       {std::pair<std::string, std::string>{"[x]", o.x_unit}, {"[y]", yu}}) {
    size_t pos;
    while ((pos = u.find(from)) != std::string::npos)
      u.replace(pos, from.size(), to);
  }
  return u;
}

const char kCss[] = R"(
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:24px auto;max-width:1180px;color:#1f2a1f;background:#fbfcf8;padding:0 16px}
h1{font-size:1.6em;margin:0 0 4px}h2{font-size:1.15em;margin:28px 0 8px;border-bottom:2px solid #cfe0c3;padding-bottom:3px}
.sub{color:#5a6b55;margin:0 0 12px}.law{font-size:1.25em;background:#eef5e8;border-left:5px solid #4f8a3c;padding:10px 14px;margin:12px 0;font-family:ui-monospace,Menlo,monospace}
.bad{background:#fdecea;border-left-color:#c0392b}
.warning{background:#fdecea;border:2px solid #c0392b;border-radius:6px;padding:8px 14px;margin:12px 0;color:#6b1d14}
.plots{display:flex;flex-wrap:wrap;gap:18px}.plot{flex:1 1 360px;max-width:560px;background:#fff;border:1px solid #dde5d6;border-radius:6px;padding:8px}
.plot h3{font-size:.95em;margin:2px 4px 4px;color:#34502a}svg{width:100%;height:auto}
table{border-collapse:collapse;margin:6px 0 10px;background:#fff}td,th{border:1px solid #dde5d6;padding:4px 10px;text-align:right;font-variant-numeric:tabular-nums}
th{background:#eef5e8}td.l,th.l{text-align:left}.note{color:#5a6b55;font-size:.9em}
.frame{fill:#fff;stroke:#9aa894}.grid{stroke:#edf0ea}.tick{font-size:11px;fill:#55624f}.label{font-size:13px;fill:#263320}
.obs{fill:#2e6da4;fill-opacity:.55}.res{fill:#b5562a;fill-opacity:.6}.fit{fill:none;stroke:#2f7d1f;stroke-width:2.6}
.one{fill:none;stroke:#555;stroke-dasharray:6 4;stroke-width:1.4}.zero{fill:none;stroke:#555;stroke-width:1.2}
.band{fill:#2f7d1f;fill-opacity:.16;stroke:none}
.ref{fill:none;stroke:#8e44ad;stroke-dasharray:8 5;stroke-width:2.2}.refbox{border-left-color:#8e44ad;background:#f4ecf7}
)";

}  // namespace

std::string FitReportHtml(const Model& model,
                          const FitData& data,
                          const FitSummary& fit,
                          const std::vector<FitSummary>& groups,
                          const FitReportOptions& options) {
  std::ostringstream h;
  h.imbue(std::locale::classic());
  const int n = static_cast<int>(data.y.size());
  const int d = model.NumInputs();
  const int p = model.NumParameters();
  const std::string yu =
      options.y_unit.empty() ? "" : " [" + options.y_unit + "]";
  const std::string xlabel =
      data.x_name + (options.x_unit.empty() || options.x_unit == data.x_name
                         ? ""
                         : " [" + options.x_unit + "]");
  const std::string ylabel = data.y_name + yu;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
    << "<meta name=\"viewport\" content=\"width=device-width,initial-scale=1\">"
    << "<title>" << Esc(options.title) << "</title><style>" << kCss
    << "</style></head><body>\n";
  h << "<h1>" << Esc(options.title) << "</h1>\n<p class=\"sub\">"
    << Esc(fit.model) << " law fitted to " << n << " measurements of "
    << Esc(data.y_name) << " against " << Esc(data.x_name);
  if (!options.data_source.empty())
    h << " from <b>" << Esc(options.data_source) << "</b>";
  h << " with Ceres (Levenberg&ndash;Marquardt)</p>\n";

  if (!fit.converged) {
    h << "<div class=\"law bad\">The fit did not converge ("
      << Esc(fit.termination) << "): " << Esc(fit.message)
      << ". No law is reported.</div></body></html>\n";
    return h.str();
  }
  // Evaluate the model at every point; plots use an even subsample.
  std::vector<double> pred(n), res(n), xs(n);
  for (int i = 0; i < n; ++i) {
    xs[i] = data.x[static_cast<size_t>(i) * d];
    pred[i] = fit.Predict(model, data.x.data() + static_cast<size_t>(i) * d);
    res[i] = data.y[i] - pred[i];
  }
  const FitQuality quality = AssessFitQuality(
      xs, data.y, pred, fit.r2, &options.pooling, options.quality);

  // The law with the fitted numbers; red when the fit is poor.
  h << "<div class=\"law" << (quality.poor ? " bad" : "") << "\">"
    << Esc(fit.formula);
  h << "<br>";
  for (int k = 0; k < p; ++k)
    h << (k ? ", &nbsp; " : "") << Esc(fit.parameter_names[k]) << " = "
      << Num(fit.parameters[k], 6);
  h << "</div>\n";
  const bool has_reference =
      static_cast<int>(options.reference_parameters.size()) == p;
  if (has_reference) {
    h << "<div class=\"law refbox\">" << Esc(options.reference_label)
      << "<br>";
    for (int k = 0; k < p; ++k)
      h << (k ? ", &nbsp; " : "") << Esc(fit.parameter_names[k]) << " = "
        << Num(options.reference_parameters[k], 6);
    h << "</div>\n";
  }
  if (quality.poor) {
    h << "<div class=\"warning\"><b>Warning: poor fit.</b><ul>";
    for (const std::string& w : quality.warnings) {
      h << "<li>" << Esc(w) << "</li>";
    }
    h << "</ul></div>\n";
  } else if (!options.pooling.Description().empty()) {
    h << "<p class=\"note\">" << Esc(options.pooling.Description())
      << ".</p>\n";
  }
  const int stride = std::max(1, (n + options.max_plotted_points - 1) /
                                     std::max(1, options.max_plotted_points));
  std::vector<double> px, py, pp, pr;
  for (int i = 0; i < n; i += stride) {
    px.push_back(xs[i]);
    py.push_back(data.y[i]);
    pp.push_back(pred[i]);
    pr.push_back(res[i]);
  }
  auto mm = [](const std::vector<double>& v) {
    const auto [a, b] = std::minmax_element(v.begin(), v.end());
    return std::make_pair(*a, *b);
  };
  const auto [xlo, xhi] = mm(xs);

  h << "<h2>Plots</h2><div class=\"plots\">\n";
  if (d == 1) {
    // Curve and confidence band of the mean: f +- t sqrt(g' C g).
    const int kSamples = 200;
    std::vector<double> cx, cy, blo, bhi;
    const double t =
        StudentTQuantile(fit.confidence_level, std::max(1, fit.dof));
    std::vector<double> g(p);
    for (int s = 0; s < kSamples; ++s) {
      const double x = xlo + (xhi - xlo) * s / (kSamples - 1);
      const double f = model.Evaluate(&x, fit.parameters.data(), g.data());
      double var = 0.0;
      if (fit.covariance_ok) {
        for (int a = 0; a < p; ++a)
          for (int b = 0; b < p; ++b) var += g[a] * fit.covariance(a, b) * g[b];
      }
      if (!std::isfinite(f)) continue;
      cx.push_back(x);
      cy.push_back(f);
      blo.push_back(f - t * std::sqrt(std::max(var, 0.0)));
      bhi.push_back(f + t * std::sqrt(std::max(var, 0.0)));
    }
    auto [ylo, yhi] = mm(py);
    for (size_t s = 0; s < cy.size(); ++s) {
      ylo = std::min(ylo, blo[s]);
      yhi = std::max(yhi, bhi[s]);
    }
    // The reference law over the same x range (dashed).
    std::vector<double> rx, ry;
    if (has_reference) {
      for (int s = 0; s < kSamples; ++s) {
        const double x = xlo + (xhi - xlo) * s / (kSamples - 1);
        const double f = model.Evaluate(
            &x, options.reference_parameters.data(), nullptr);
        if (!std::isfinite(f)) continue;
        rx.push_back(x);
        ry.push_back(f);
        ylo = std::min(ylo, f);
        yhi = std::max(yhi, f);
      }
    }
    Chart c(xlo, xhi, ylo, yhi);
    c.Band(cx, blo, bhi);
    c.Points(px, py, "obs");
    c.Line(cx, cy, "fit");
    if (!rx.empty()) c.Line(rx, ry, "ref");
    h << "<div class=\"plot\"><h3>Measurements and fitted law ("
      << Num(fit.confidence_level * 100, 3)
      << "% confidence band of the mean"
      << (has_reference ? "; dashed: " + Esc(options.reference_label) : "")
      << ")</h3>"
      << c.Svg(xlabel, ylabel,
               "measurements and fitted curve against " + data.x_name)
      << "</div>\n";
    // Residuals.
    auto [rlo, rhi] = mm(pr);
    const double rmax = std::max(std::abs(rlo), std::abs(rhi));
    Chart r(xlo, xhi, -rmax, rmax);
    r.Line({r.x0(), r.x1()}, {0.0, 0.0}, "zero");
    r.Points(px, pr, "res");
    h << "<div class=\"plot\"><h3>Residuals (observed &minus; fitted)</h3>"
      << r.Svg(xlabel, "residual" + yu, "residuals against " + data.x_name)
      << "</div>\n";
  }
  {
    auto [a, b] = mm(py);
    auto [c0, c1] = mm(pp);
    const double lo = std::min(a, c0), hi = std::max(b, c1);
    Chart c(lo, hi, lo, hi);
    c.Line({c.x0(), c.x1()}, {c.x0(), c.x1()}, "one");
    c.Points(pp, py, "obs");
    h << "<div class=\"plot\"><h3>Observed against predicted (dashed: 1:1)</h3>"
      << c.Svg("predicted " + data.y_name + yu, "observed " + data.y_name + yu,
               "observed against predicted with the 1:1 line")
      << "</div>\n";
  }
  h << "</div>\n";
  if (stride > 1)
    h << "<p class=\"note\">Plots show every " << stride << "th of the " << n
      << " points; all statistics use every point.</p>\n";

  // Parameter table.
  const int level = static_cast<int>(std::round(fit.confidence_level * 100));
  h << "<h2>Parameters</h2><table><tr><th class=\"l\">parameter</th><th "
       "class=\"l\">meaning</th>"
    << "<th class=\"l\">unit</th><th>estimate</th><th>std. error</th><th>"
    << level << "% CI low</th><th>" << level << "% CI high</th>"
    << (has_reference ? "<th>reference</th><th>in CI</th>" : "")
    << "</tr>\n";
  const std::vector<ParameterInfo> info = model.Parameters();
  for (int k = 0; k < p; ++k) {
    h << "<tr><td class=\"l\">" << Esc(fit.parameter_names[k])
      << "</td><td class=\"l\">"
      << Esc(k < static_cast<int>(info.size()) ? info[k].description : "")
      << "</td><td class=\"l\">"
      << Esc(Unit(k < static_cast<int>(fit.parameter_units.size())
                      ? fit.parameter_units[k]
                      : "",
                  options))
      << "</td><td>" << Num(fit.parameters[k], 7) << "</td><td>"
      << Num(fit.std_errors[k], 4) << "</td><td>"
      << Num(fit.confidence_intervals[k].first, 6) << "</td><td>"
      << Num(fit.confidence_intervals[k].second, 6) << "</td>";
    if (has_reference) {
      const double r = options.reference_parameters[k];
      const bool in = r >= fit.confidence_intervals[k].first &&
                      r <= fit.confidence_intervals[k].second;
      h << "<td>" << Num(r, 6) << "</td><td>" << (in ? "yes" : "no")
        << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n";
  if (!fit.covariance_message.empty())
    h << "<p class=\"note\">" << Esc(fit.covariance_message) << "</p>\n";
  if (fit.covariance_ok && p > 1) {
    h << "<p class=\"note\">Correlation of the "
         "estimates:</p><table><tr><th></th>";
    for (int k = 0; k < p; ++k)
      h << "<th>" << Esc(fit.parameter_names[k]) << "</th>";
    h << "</tr>";
    for (int a = 0; a < p; ++a) {
      h << "<tr><th>" << Esc(fit.parameter_names[a]) << "</th>";
      for (int b = 0; b < p; ++b)
        h << "<td>" << Num(fit.correlation(a, b), 3) << "</td>";
      h << "</tr>";
    }
    h << "</table>\n";
  }

  h << "<h2>Goodness of fit</h2><table>"
    << "<tr><th class=\"l\">n</th><td>" << fit.n
    << "</td><th class=\"l\">degrees of freedom</th><td>" << fit.dof
    << "</td></tr>"
    << "<tr><th class=\"l\">RSS</th><td>" << Num(fit.rss, 7)
    << "</td><th class=\"l\">residual std. error</th><td>"
    << Num(fit.residual_std_error, 5) << Esc(yu) << "</td></tr>"
    << "<tr><th class=\"l\">R&sup2; (1 &minus; RSS/SST)</th><td>"
    << Num(fit.r2, 5) << "</td><th class=\"l\">log-likelihood</th><td>"
    << Num(fit.log_likelihood, 7) << "</td></tr>"
    << "<tr><th class=\"l\">AIC</th><td>" << Num(fit.aic, 7)
    << "</td><th class=\"l\">BIC</th><td>" << Num(fit.bic, 7) << "</td></tr>"
    << "<tr><th class=\"l\">loss</th><td>" << ToString(fit.loss)
    << (fit.loss == LossType::kNone ? ""
                                    : " (scale " + Num(fit.loss_scale, 4) + ")")
    << "</td><th class=\"l\">solver</th><td>" << Esc(fit.termination) << ", "
    << fit.iterations << " iterations</td></tr></table>\n"
    << "<p class=\"note\">AIC/BIC in the R convention (logLik.nls; the "
       "residual variance counts as a parameter, k = p + 1).</p>\n";

  ValidationStatistics vs;
  if (ComputeValidationStatistics(data.y, pred, &vs).ok()) {
    h << "<h2>Agreement with the measurements</h2>"
      << "<p class=\"note\">The law against the data it was fitted on (use "
      << "<code>plantkit validate --cv K</code> or held-out data for an honest "
         "test). "
      << "Bias = mean(predicted &minus; observed): positive means the law "
         "over-predicts.</p>"
      << "<table><tr><th>Bias</th><th>MSD</th><th>RMSD</th><th>RRMSE "
         "%</th><th>SPE</th><th>MAE</th>"
      << "<th>EF</th><th>d</th><th>r</th><th>R&sup2;</th></tr><tr>";
    for (double v : {vs.bias, vs.msd, vs.rmsd, vs.rrmse, vs.spe, vs.mae, vs.ef,
                     vs.d, vs.r, vs.r2})
      h << "<td>" << Num(v, 5) << "</td>";
    h << "</tr></table><table><tr><th class=\"l\">MSD "
         "decomposition</th><th>SB</th><th>SDSD / NU</th><th>LCS / "
         "LC</th><th>sum</th></tr>"
      << "<tr><td class=\"l\">Kobayashi &amp; Salam (2000)</td><td>"
      << Num(vs.sb, 5) << "</td><td>" << Num(vs.sdsd, 5) << "</td><td>"
      << Num(vs.lcs, 5) << "</td><td>" << Num(vs.sb + vs.sdsd + vs.lcs, 5)
      << "</td></tr><tr><td class=\"l\">Gauch et al. (2003)</td><td>"
      << Num(vs.sb, 5) << "</td><td>" << Num(vs.nu, 5) << "</td><td>"
      << Num(vs.lc, 5) << "</td><td>" << Num(vs.sb + vs.nu + vs.lc, 5)
      << "</td></tr></table>\n";
  }

  if (!groups.empty()) {
    h << "<h2>Fits per group</h2><table><tr><th "
         "class=\"l\">group</th><th>n</th>";
    for (int k = 0; k < p; ++k)
      h << "<th>" << Esc(fit.parameter_names[k]) << " &plusmn; SE</th>";
    h << "<th>RSE</th><th>R&sup2;</th><th class=\"l\">status</th></tr>\n";
    for (const FitSummary& g : groups) {
      h << "<tr><td class=\"l\">" << Esc(g.group) << "</td><td>" << g.n
        << "</td>";
      for (int k = 0; k < p; ++k) {
        if (g.converged && k < static_cast<int>(g.parameters.size()))
          h << "<td>" << Num(g.parameters[k], 5) << " &plusmn; "
            << Num(g.std_errors[k], 3) << "</td>";
        else
          h << "<td>&ndash;</td>";
      }
      h << "<td>" << (g.converged ? Num(g.residual_std_error, 4) : "&ndash;")
        << "</td><td>" << (g.converged ? Num(g.r2, 4) : "&ndash;")
        << "</td><td class=\"l\">" << (g.converged ? "ok" : Esc(g.message))
        << "</td></tr>\n";
    }
    h << "</table>\n";
  }
  h << "<p class=\"note\">Written by plantkit. Standard errors from "
       "(J&#7488;J)&#8315;&sup1; s&sup2;; "
    << "intervals are Wald t intervals.</p>\n</body></html>\n";
  return h.str();
}

Status WriteFitReport(const std::string& path,
                      const Model& model,
                      const FitData& data,
                      const FitSummary& fit,
                      const std::vector<FitSummary>& groups,
                      const FitReportOptions& options) {
  const std::string html = FitReportHtml(model, data, fit, groups, options);
  return WriteFileAtomically(path, [&](std::ostream& out) {
    out << html;
    return Status::Ok();
  });
}

bool SeedAppleLaw(const std::string& role,
                  const std::string& model,
                  const std::string& y_unit,
                  std::vector<double>* parameters,
                  std::string* label) {
  if (role == "leaf_inclination" && model == "exp-decay") {
    // LI = a0 exp(-LP / a1) + a2: a0 and a2 carry y, a1 is in ranks.
    double f = 0.0;
    if (y_unit == "deg") f = 1.0;
    if (y_unit == "rad") f = 3.14159265358979323846 / 180.0;
    if (f == 0.0) return false;
    *parameters = {116.7 * f, 1.525, -29.11 * f};
    *label = "seed apple law: LI = 116.7 exp(-LP / 1.525) - 29.11 [deg]";
    return true;
  }
  if (role == "internode_length" && model == "quadratic") {
    double f = 0.0;  // from cm
    if (y_unit == "cm") f = 1.0;
    if (y_unit == "mm") f = 10.0;
    if (y_unit == "m") f = 0.01;
    if (f == 0.0) return false;
    *parameters = {-0.06 * f, 0.821 * f, 3.707 * f};
    *label = "seed apple law: y = -0.06 x^2 + 0.821 x + 3.707 [cm]";
    return true;
  }
  return false;
}

bool IsAppleSpeciesName(const std::string& name) {
  std::string s;
  for (char c : name) s += static_cast<char>(std::tolower(
                          static_cast<unsigned char>(c)));
  return s == "apple" || s.rfind("malus", 0) == 0 ||
         s.find("apple") != std::string::npos;
}

}  // namespace plantkit
