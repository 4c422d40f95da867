#include "plantkit/modeling/flower/floral_diagram.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "plantkit/data_formats/check.h"
#include "plantkit/data_formats/enum_names.h"
#include "plantkit/modeling/flower/organ_filling.h"

namespace plantkit {
namespace flower {
namespace {

const EnumName<OrganKind> kOrganNames[] = {
    {OrganKind::kPistil, "pistil"}, {OrganKind::kStamen, "stamen"},
    {OrganKind::kPetal, "petal"},   {OrganKind::kSepal, "sepal"},
    {OrganKind::kBract, "bract"},
};
const EnumName<Symmetry> kSymmetryNames[] = {
    {Symmetry::kRadial, "radial"}, {Symmetry::kBilateral, "bilateral"}};
const EnumName<OvaryPosition> kOvaryNames[] = {
    {OvaryPosition::kSuperior, "superior"},
    {OvaryPosition::kHalfInferior, "half-inferior"},
    {OvaryPosition::kInferior, "inferior"}};
const EnumName<WhorlLayout> kLayoutNames[] = {
    {WhorlLayout::kUniform, "uniform"},
    {WhorlLayout::kFree, "free"},
    {WhorlLayout::kIndefinite, "indefinite"}};

constexpr int kMaxOrgansPerWhorl = 100000;

}  // namespace

const char* ToString(OrganKind kind) { return NameOf(kOrganNames, kind); }
bool FromString(const std::string& name, OrganKind* kind) {
  return ValueOf(kOrganNames, name, kind);
}
const char* ToString(Symmetry s) { return NameOf(kSymmetryNames, s); }
bool FromString(const std::string& name, Symmetry* s) {
  return ValueOf(kSymmetryNames, name, s);
}
const char* ToString(OvaryPosition p) { return NameOf(kOvaryNames, p); }
bool FromString(const std::string& name, OvaryPosition* p) {
  return ValueOf(kOvaryNames, name, p);
}
const char* ToString(WhorlLayout l) { return NameOf(kLayoutNames, l); }
bool FromString(const std::string& name, WhorlLayout* l) {
  return ValueOf(kLayoutNames, name, l);
}

int FloralDiagram::CountWhorls(OrganKind kind) const {
  return static_cast<int>(
      std::count_if(whorls.begin(), whorls.end(),
                    [kind](const Whorl& w) { return w.kind == kind; }));
}

bool FloralDiagram::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  double previous = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double r = region_outer[k];
    if (!(std::isfinite(r) && r > previous && r <= 1.0)) {
      std::ostringstream m;
      m << "regions[" << k << "]: " << r
        << " (region radii must increase strictly within (0, 1]: pistil < "
           "stamen < petal < sepal)";
      return fail(m.str());
    }
    previous = r;
  }
  if (!(std::isfinite(median_deg))) return fail("median_deg: not a number");
  if (!(bilateral_strength >= 0.0 && bilateral_strength < 1.0)) {
    return fail("bilateral_strength: must be in [0, 1)");
  }
  if (whorls.empty()) return fail("whorls: a flower needs at least one whorl");
  if (whorls.size() > 1000) return fail("whorls: more than 1000 whorls");
  for (size_t i = 0; i < whorls.size(); ++i) {
    const Whorl& w = whorls[i];
    const std::string field = "whorls[" + std::to_string(i) + "].";
    if (!(std::isfinite(w.size) && w.size > 0.0 && w.size <= 100.0)) {
      return fail(field + "size: must be in (0, 100]");
    }
    if (!std::isnan(w.phase_deg) && !std::isfinite(w.phase_deg)) {
      return fail(field + "phase_deg: not finite");
    }
    switch (w.layout) {
      case WhorlLayout::kUniform:
        if (w.count < 1 || w.count > kMaxOrgansPerWhorl) {
          return fail(field + "count: " + std::to_string(w.count) +
                      " (must be in [1, 100000])");
        }
        break;
      case WhorlLayout::kFree:
        if (w.positions.empty() || w.positions.size() > kMaxOrgansPerWhorl) {
          return fail(field +
                      "positions: a free whorl needs 1 to 100000 positions");
        }
        for (size_t j = 0; j < w.positions.size(); ++j) {
          const FreePosition& p = w.positions[j];
          if (!(p.band_fraction >= 0.0 && p.band_fraction <= 1.0) ||
              !std::isfinite(p.angle_deg)) {
            return fail(field + "positions[" + std::to_string(j) +
                        "]: band fraction in [0, 1] and a finite angle");
          }
        }
        break;
      case WhorlLayout::kIndefinite:
        if (w.count < 0 || w.count > kMaxOrgansPerWhorl) {
          return fail(field + "count: must be 0 (area rule) or in [1, 100000]");
        }
        if (w.min_count < 0 || w.min_count > kMaxOrgansPerWhorl ||
            (w.count > 0 && w.min_count > w.count)) {
          return fail(field + "min_count: must be in [0, count]");
        }
        if (!(std::isfinite(w.organ_radius) && w.organ_radius >= 1e-4 &&
              w.organ_radius <= 1.0)) {
          return fail(field +
                      "organ_radius: must be in [1e-4, 1] (diagram units)");
        }
        break;
    }
    if (w.adnate_to != -1) {
      if (w.adnate_to < 0 || w.adnate_to >= static_cast<int>(whorls.size()) ||
          w.adnate_to == static_cast<int>(i)) {
        return fail(field + "adnate_to: " + std::to_string(w.adnate_to) +
                    " is not another whorl");
      }
      const Whorl& host = whorls[w.adnate_to];
      if (static_cast<int>(host.kind) <= static_cast<int>(w.kind)) {
        return fail(field + "adnate_to: the host whorl (" +
                    std::string(ToString(host.kind)) +
                    ") must lie outside this one (" + ToString(w.kind) + ")");
      }
      if (host.layout == WhorlLayout::kIndefinite) {
        return fail(field +
                    "adnate_to: cannot be borne on an indefinite whorl");
      }
    }
  }
  return true;
}

int DiagramLayout::CountOrgans(OrganKind kind) const {
  return static_cast<int>(
      std::count_if(organs.begin(), organs.end(),
                    [kind](const DiagramOrgan& o) { return o.kind == kind; }));
}
int DiagramLayout::CountInWhorl(int whorl) const {
  return static_cast<int>(std::count_if(
      organs.begin(), organs.end(),
      [whorl](const DiagramOrgan& o) { return o.whorl == whorl; }));
}

std::vector<int> WhorlsOutsideIn(const FloralDiagram& diagram) {
  std::vector<int> order(diagram.whorls.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&diagram](int a, int b) {
    return static_cast<int>(diagram.whorls[a].kind) >
           static_cast<int>(diagram.whorls[b].kind);
  });
  return order;
}

std::vector<WhorlBand> WhorlBands(const FloralDiagram& diagram) {
  std::vector<WhorlBand> bands(diagram.whorls.size());
  for (int kind = 0; kind <= 4; ++kind) {
    const double inner = kind == 0 ? 0.0 : diagram.region_outer[kind - 1];
    const double outer = kind == 4 ? 1.0 : diagram.region_outer[kind];
    std::vector<int> members;
    for (size_t i = 0; i < diagram.whorls.size(); ++i) {
      if (static_cast<int>(diagram.whorls[i].kind) == kind) {
        members.push_back(static_cast<int>(i));
      }
    }
    if (members.empty()) continue;
    const double width = (outer - inner) / static_cast<double>(members.size());
    for (size_t j = 0; j < members.size(); ++j) {
      bands[members[j]].outer = outer - width * static_cast<double>(j);
      bands[members[j]].inner = outer - width * static_cast<double>(j + 1);
    }
  }
  return bands;
}

DiagramLayout LayoutFloralDiagram(const FloralDiagram& diagram) {
  std::string error;
  PLANTKIT_CHECK(diagram.IsValid(&error)) << error;
  DiagramLayout layout;
  layout.bands = WhorlBands(diagram);
  layout.ring_radius.assign(diagram.whorls.size(), 0.0);
  const double median = diagram.median_deg * M_PI / 180.0;
  // Phase of the whorl just outside, and its organ spacing, for alternation.
  double outer_phase = std::numeric_limits<double>::quiet_NaN();
  double outer_spacing = 0.0;
  for (int w : WhorlsOutsideIn(diagram)) {
    const Whorl& whorl = diagram.whorls[w];
    const WhorlBand& band = layout.bands[w];
    auto add = [&](int index, double radius, double angle) {
      DiagramOrgan o;
      o.kind = whorl.kind;
      o.whorl = w;
      o.index = index;
      o.radius = radius;
      o.angle = angle;
      o.size = whorl.size;
      if (diagram.symmetry == Symmetry::kBilateral &&
          whorl.kind != OrganKind::kPistil) {
        o.size *= 1.0 + diagram.bilateral_strength * std::cos(angle - median);
      }
      layout.organs.push_back(o);
    };
    if (whorl.layout == WhorlLayout::kUniform) {
      const int n = whorl.count;
      const double spacing = 2.0 * M_PI / n;
      double phase;
      if (!std::isnan(whorl.phase_deg)) {
        phase = whorl.phase_deg * M_PI / 180.0;
      } else if (std::isnan(outer_phase)) {
        phase = M_PI / 2.0;  // organ 0 on the median, adaxial side
      } else {
        phase = outer_phase + 0.5 * outer_spacing;
      }
      // A fused gynoecium, or a single organ of the innermost region, stands
      // on the centre.
      const bool central =
          whorl.kind == OrganKind::kPistil && (n == 1 || whorl.connate);
      const double radius = central ? 0.0 : 0.5 * (band.inner + band.outer);
      layout.ring_radius[w] = radius;
      if (central) {
        add(0, 0.0, phase);
      } else {
        for (int i = 0; i < n; ++i) add(i, radius, phase + spacing * i);
      }
      outer_phase = phase;
      outer_spacing = spacing;
    } else if (whorl.layout == WhorlLayout::kFree) {
      layout.ring_radius[w] = 0.5 * (band.inner + band.outer);
      for (size_t i = 0; i < whorl.positions.size(); ++i) {
        const FreePosition& p = whorl.positions[i];
        add(static_cast<int>(i),
            band.inner + p.band_fraction * (band.outer - band.inner),
            p.angle_deg * M_PI / 180.0);
      }
      outer_phase = whorl.positions[0].angle_deg * M_PI / 180.0;
      outer_spacing = 2.0 * M_PI / whorl.positions.size();
    } else {
      // Flat disk: the profile is the radius itself, from the band's inner
      // edge (the apex side) outwards.
      const std::vector<Eigen::Vector2d> profile = {{0.0, 0.0}, {1.0, 0.0}};
      OrganFillingOptions fill;
      fill.max_organs = whorl.count;
      fill.start_angle_deg =
          std::isnan(whorl.phase_deg) ? 0.0 : whorl.phase_deg;
      double rho = whorl.organ_radius;
      const double s0 = band.inner, s1 = band.outer;
      std::vector<FilledOrgan> filled = FillSurfaceOfRevolution(
          profile, s0, s1, [rho](double) { return rho; }, fill);
      if (static_cast<int>(filled.size()) < whorl.min_count) {
        // Shrink the organs until min_count of them fit the band.
        const double area = SurfaceOfRevolutionArea(profile, s0, s1);
        rho = std::sqrt(area / (M_PI * whorl.min_count)) * 0.999;
        filled = FillSurfaceOfRevolution(
            profile, s0, s1, [rho](double) { return rho; }, fill);
      }
      layout.ring_radius[w] = 0.5 * (band.inner + band.outer);
      for (size_t i = 0; i < filled.size(); ++i) {
        add(static_cast<int>(i), filled[i].arc_length, filled[i].angle);
      }
      outer_phase = std::numeric_limits<double>::quiet_NaN();
    }
  }
  return layout;
}

}  // namespace flower
}  // namespace plantkit
