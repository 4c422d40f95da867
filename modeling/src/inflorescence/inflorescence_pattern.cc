#include "plantkit/modeling/inflorescence/inflorescence_pattern.h"

#include <cmath>
#include <functional>

#include "plantkit/data_formats/check.h"
#include "plantkit/data_formats/enum_names.h"

namespace plantkit {
namespace inflorescence {
namespace {

const EnumName<Branching> kBranchingNames[] = {
    {Branching::kMonopodial, "monopodial"},
    {Branching::kSympodial, "sympodial"}};
const EnumName<Arrangement> kArrangementNames[] = {
    {Arrangement::kAxis, "axis"},
    {Arrangement::kUmbel, "umbel"},
    {Arrangement::kHead, "head"},
    {Arrangement::kSpadix, "spadix"}};
const EnumName<SideRule> kSideNames[] = {{SideRule::kSame, "same"},
                                         {SideRule::kAlternate, "alternate"}};

bool In(double v, double lo, double hi) {
  return std::isfinite(v) && v >= lo && v <= hi;
}

// Preset builders.
PatternLevel Raceme(int n) {
  PatternLevel l;
  l.laterals = n;
  return l;
}
PatternLevel Cyme(int k, int depth, SideRule side, bool planar) {
  PatternLevel l;
  l.branching = Branching::kSympodial;
  l.k = k;
  l.depth = depth;
  l.side = side;
  l.planar = planar;
  return l;
}

struct Preset {
  const char* name;
  const char* summary;
  std::function<void(InflorescencePattern*)> make;
};

const std::vector<Preset>& Presets() {
  static const std::vector<Preset> presets = {
      {"raceme",
       "indeterminate: pedicellate flowers along one unbranched axis (lupin, "
       "lily)",
       [](InflorescencePattern* p) { p->levels = {Raceme(12)}; }},
      {"spike", "raceme with sessile flowers (plantain, lavender)",
       [](InflorescencePattern* p) {
         PatternLevel l = Raceme(24);
         l.branch_length = {0.0, 0.0};
         l.branch_angle_deg = {50, 40};
         p->levels = {l};
       }},
      {"catkin", "pendulous spike of small unisexual flowers (birch, willow)",
       [](InflorescencePattern* p) {
         PatternLevel l = Raceme(40);
         l.branch_length = {0.0, 0.0};
         l.branch_angle_deg = {70, 70};
         l.flower_size = {0.4, 0.4};
         l.axis_length = 0.06;
         l.start = 0.05;
         p->levels = {l};
         p->axis_stroke = {
             {0.0, 0.0}, {0.01, -0.02}, {0.015, -0.04}, {0.017, -0.06}};
       }},
      {"spadix",
       "spike on a thick fleshy axis, flowers filled by area (Araceae)",
       [](InflorescencePattern* p) {
         PatternLevel l = Raceme(0);
         l.arrangement = Arrangement::kSpadix;
         l.axis_length = 0.08;
         l.head_radius = 0.006;
         l.head_height = 0.6;
         l.floret_radius = 0.0012;
         l.flower_size = {0.25, 0.25};
         p->levels = {l};
       }},
      {"corymb",
       "raceme whose lower pedicels are longer so the flowers end level "
       "(candytuft)",
       [](InflorescencePattern* p) {
         PatternLevel l = Raceme(12);
         l.level_tops = true;
         l.axis_length = 0.04;
         l.branch_angle_deg = {55, 20};
         p->levels = {l};
       }},
      {"umbel", "unelongated axis: every pedicel from its tip (onion)",
       [](InflorescencePattern* p) {
         PatternLevel l = Raceme(16);
         l.arrangement = Arrangement::kUmbel;
         l.branch_angle_deg = {75, 10};
         l.branch_length = {0.04, 0.04};
         p->levels = {l};
       }},
      {"head",
       "capitulum: sessile florets filled by area on a flat receptacle "
       "(sunflower, daisy)",
       [](InflorescencePattern* p) {
         PatternLevel l = Raceme(0);
         l.arrangement = Arrangement::kHead;
         l.head_radius = 0.02;
         l.head_height = 0.004;
         l.floret_radius = 0.0012;
         l.flower_size = {0.25, 0.25};
         p->levels = {l};
       }},
      {"panicle",
       "branched raceme, lower laterals longer and more branched (oat, lilac)",
       [](InflorescencePattern* p) {
         PatternLevel a = Raceme(8);
         a.branch_length = {0.06, 0.02};
         a.branch_angle_deg = {55, 30};
         PatternLevel b = Raceme(6);
         b.branch_length = {0.01, 0.006};
         p->levels = {a, b};
       }},
      {"compound-raceme",
       "each lateral of a raceme is a raceme (double raceme)",
       [](InflorescencePattern* p) {
         PatternLevel a = Raceme(8);
         a.branch_length = {0.04, 0.04};
         PatternLevel b = Raceme(5);
         b.branch_length = {0.008, 0.008};
         p->levels = {a, b};
       }},
      {"compound-spike", "spike of spikelets (wheat)",
       [](InflorescencePattern* p) {
         PatternLevel a = Raceme(14);
         a.divergence_deg = 180.0;
         a.branch_angle_deg = {30, 30};
         a.branch_length = {0.012, 0.012};
         PatternLevel b = Raceme(4);
         b.branch_length = {0.0, 0.0};
         b.flower_size = {0.4, 0.4};
         p->levels = {a, b};
       }},
      {"compound-corymb",
       "branched corymb, flowers end level (hawthorn, rowan)",
       [](InflorescencePattern* p) {
         PatternLevel a = Raceme(6);
         a.level_tops = true;
         a.axis_length = 0.04;
         a.branch_angle_deg = {50, 20};
         PatternLevel b = Raceme(4);
         b.arrangement = Arrangement::kUmbel;
         b.branch_length = {0.01, 0.01};
         b.branch_angle_deg = {45, 10};
         p->levels = {a, b};
       }},
      {"compound-umbel", "umbel of umbellets (carrot, dill)",
       [](InflorescencePattern* p) {
         PatternLevel a = Raceme(12);
         a.arrangement = Arrangement::kUmbel;
         a.branch_angle_deg = {70, 15};
         a.branch_length = {0.06, 0.06};
         PatternLevel b = Raceme(14);
         b.arrangement = Arrangement::kUmbel;
         b.branch_angle_deg = {60, 10};
         b.branch_length = {0.01, 0.01};
         b.flower_size = {0.35, 0.35};
         p->levels = {a, b};
       }},
      {"compound-head", "head of heads, syncephalium (Echinops)",
       [](InflorescencePattern* p) {
         PatternLevel a = Raceme(0);
         a.arrangement = Arrangement::kHead;
         a.head_radius = 0.015;
         a.head_height = 0.012;
         a.floret_radius = 0.004;
         a.branch_length = {0.004, 0.004};
         PatternLevel b = Raceme(0);
         b.arrangement = Arrangement::kHead;
         b.head_radius = 0.003;
         b.head_height = 0.002;
         b.floret_radius = 0.0008;
         b.flower_size = {0.15, 0.15};
         p->levels = {a, b};
       }},
      {"dichasium",
       "determinate: terminal flower and two opposite laterals (stitchwort)",
       [](InflorescencePattern* p) {
         p->levels = {Cyme(2, 1, SideRule::kAlternate, true)};
       }},
      {"compound-dichasium",
       "dichasium repeated over several orders (Caryophyllaceae)",
       [](InflorescencePattern* p) {
         p->levels = {Cyme(2, 3, SideRule::kAlternate, false)};
       }},
      {"pleiochasium",
       "more than two laterals below each terminal flower (Euphorbia)",
       [](InflorescencePattern* p) {
         p->levels = {Cyme(3, 2, SideRule::kAlternate, false)};
       }},
      {"drepanium",
       "monochasium, laterals always on the same side, in one plane: a sickle "
       "(Juncus)",
       [](InflorescencePattern* p) {
         p->levels = {Cyme(1, 8, SideRule::kSame, true)};
       }},
      {"rhipidium",
       "monochasium, laterals alternately left and right in one plane: a fan "
       "(Iris)",
       [](InflorescencePattern* p) {
         p->levels = {Cyme(1, 8, SideRule::kAlternate, true)};
       }},
      {"bostryx",
       "monochasium, same side, successive planes turning: a helix "
       "(Hemerocallis)",
       [](InflorescencePattern* p) {
         p->levels = {Cyme(1, 8, SideRule::kSame, false)};
       }},
      {"cincinnus",
       "monochasium, alternate sides, planes turning: a coiled zig-zag "
       "(forget-me-not)",
       [](InflorescencePattern* p) {
         PatternLevel l = Cyme(1, 12, SideRule::kAlternate, false);
         l.child_ratio = 0.85;
         l.lateral_angle_deg = 30;
         p->levels = {l};
       }},
      {"cymose-umbel",
       "pseudumbel: condensed cymes with long pedicels (Geranium, Hoya)",
       [](InflorescencePattern* p) {
         PatternLevel l = Cyme(3, 2, SideRule::kAlternate, false);
         l.child_ratio = 0.15;
         l.lateral_angle_deg = 55;
         l.pedicel_length = 0.03;
         p->levels = {l};
       }},
      {"glomerule",
       "dense cluster of subsessile flowers from condensed cymes (Buxus)",
       [](InflorescencePattern* p) {
         PatternLevel l = Cyme(2, 3, SideRule::kAlternate, false);
         l.unit_length = 0.004;
         l.child_ratio = 0.5;
         l.lateral_angle_deg = 60;
         l.pedicel_length = 0.001;
         l.size_ratio = 1.0;
         p->levels = {l};
       }},
      {"verticillaster",
       "pairs of condensed cymes at opposite nodes, looking whorled "
       "(Lamiaceae)",
       [](InflorescencePattern* p) {
         PatternLevel a = Raceme(12);
         a.per_node = 2;
         a.divergence_deg = 90.0;
         a.branch_length = {0.003, 0.003};
         a.branch_angle_deg = {70, 70};
         PatternLevel b = Cyme(2, 2, SideRule::kAlternate, false);
         b.unit_length = 0.002;
         b.child_ratio = 0.6;
         b.lateral_angle_deg = 50;
         b.pedicel_length = 0.001;
         b.size_ratio = 1.0;
         p->levels = {a, b};
       }},
      {"thyrse",
       "indeterminate main axis bearing cymes (horse-chestnut, grape, lilac)",
       [](InflorescencePattern* p) {
         PatternLevel a = Raceme(10);
         a.branch_length = {0.02, 0.008};
         a.branch_angle_deg = {55, 35};
         PatternLevel b = Cyme(2, 2, SideRule::kAlternate, false);
         b.unit_length = 0.01;
         p->levels = {a, b};
       }},
  };
  return presets;
}

}  // namespace

const char* ToString(Branching b) { return NameOf(kBranchingNames, b); }
bool FromString(const std::string& n, Branching* b) {
  return ValueOf(kBranchingNames, n, b);
}
const char* ToString(Arrangement a) { return NameOf(kArrangementNames, a); }
bool FromString(const std::string& n, Arrangement* a) {
  return ValueOf(kArrangementNames, n, a);
}
const char* ToString(SideRule s) { return NameOf(kSideNames, s); }
bool FromString(const std::string& n, SideRule* s) {
  return ValueOf(kSideNames, n, s);
}

double FibonacciDivergenceDeg(int n) {
  PLANTKIT_CHECK(n >= 1 && n <= 60) << "n = " << n << " (must be in [1, 60])";
  double f0 = 1.0, f1 = 1.0;  // F_n, F_{n+1}
  for (int i = 1; i < n; ++i) {
    const double f2 = f0 + f1;
    f0 = f1;
    f1 = f2;
  }
  return 360.0 * f0 / (f0 + f1);
}

bool InflorescencePattern::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (levels.empty() || levels.size() > 4) return fail("levels: 1 to 4 levels");
  for (size_t i = 0; i < levels.size(); ++i) {
    const PatternLevel& l = levels[i];
    const std::string f = "levels[" + std::to_string(i) + "].";
    if (l.laterals < 0 || l.laterals > 100000)
      return fail(f + "laterals: must be in [0, 100000]");
    if (l.laterals == 0 && l.branching == Branching::kMonopodial &&
        l.arrangement != Arrangement::kHead &&
        l.arrangement != Arrangement::kSpadix && !l.terminal_flower) {
      return fail(f + "laterals: an axis or umbel needs at least one lateral");
    }
    if (l.per_node < 1 || l.per_node > 12)
      return fail(f + "per_node: must be in [1, 12]");
    if (!In(l.axis_length, 1e-4, 10.0))
      return fail(f + "axis_length: must be in [1e-4, 10] m");
    if (!In(l.branch_angle_deg.bottom, -180, 180) ||
        !In(l.branch_angle_deg.top, -180, 180)) {
      return fail(f + "branch_angle_deg: must be in [-180, 180]");
    }
    if (!In(l.branch_length.bottom, 0, 10) || !In(l.branch_length.top, 0, 10)) {
      return fail(f + "branch_length: must be in [0, 10] m");
    }
    if (!In(l.flower_size.bottom, 1e-3, 100) ||
        !In(l.flower_size.top, 1e-3, 100)) {
      return fail(f + "flower_size: must be in [0.001, 100]");
    }
    if (!In(l.divergence_deg, -360, 360))
      return fail(f + "divergence_deg: must be in [-360, 360]");
    if (!(std::isfinite(l.start) && l.start >= 0.0 && l.start < 1.0))
      return fail(f + "start: must be in [0, 1)");
    if (!In(l.head_radius, 1e-5, 10))
      return fail(f + "head_radius: must be in [1e-5, 10] m");
    if (!In(l.head_height, 0, 10))
      return fail(f + "head_height: must be in [0, 10]");
    if (l.arrangement == Arrangement::kSpadix &&
        !(l.head_height > 0 && l.head_height <= 1)) {
      return fail(
          f + "head_height: a spadix's flowered fraction must be in (0, 1]");
    }
    if (!In(l.floret_radius, 1e-5, 10))
      return fail(f + "floret_radius: must be in [1e-5, 10] m");
    if (l.k < 1 || l.k > 12) return fail(f + "k: must be in [1, 12]");
    if (l.depth < 0 || l.depth > 20)
      return fail(f + "depth: must be in [0, 20]");
    if (!In(l.unit_length, 1e-5, 10))
      return fail(f + "unit_length: must be in [1e-5, 10] m");
    if (!(std::isfinite(l.child_ratio) && l.child_ratio > 0 &&
          l.child_ratio <= 2))
      return fail(f + "child_ratio: must be in (0, 2]");
    if (!In(l.lateral_angle_deg, -180, 180))
      return fail(f + "lateral_angle_deg: must be in [-180, 180]");
    if (!(std::isfinite(l.size_ratio) && l.size_ratio > 0 && l.size_ratio <= 2))
      return fail(f + "size_ratio: must be in (0, 2]");
    if (!In(l.pedicel_length, 0, 10))
      return fail(f + "pedicel_length: must be in [0, 10] m");
  }
  if (!axis_stroke.empty()) {
    if (axis_stroke.size() < 2 || axis_stroke.size() > 100000)
      return fail("axis: 2 to 100000 points");
    double length = 0.0;
    for (size_t i = 0; i < axis_stroke.size(); ++i) {
      if (!axis_stroke[i].allFinite() ||
          axis_stroke[i].cwiseAbs().maxCoeff() > 100)
        return fail("axis: finite points within 100 m");
      if (i) length += (axis_stroke[i] - axis_stroke[i - 1]).norm();
    }
    if (length <= 0) return fail("axis: the stroke has zero length");
  }
  if (!In(stem_radius, 1e-6, 1))
    return fail("stem_radius: must be in [1e-6, 1] m");
  if (!In(pedicel_radius, 1e-6, 1))
    return fail("pedicel_radius: must be in [1e-6, 1] m");
  if (!In(softness, 0, 1000)) return fail("softness: must be in [0, 1000]");
  if (!In(phototropism, 0, 1)) return fail("phototropism: must be in [0, 1]");
  if (!light.allFinite() || light.norm() < 1e-9)
    return fail("light: a finite non-zero direction");
  if (!std::isnan(time) && !In(time, 0, 1))
    return fail("time: must be in [0, 1]");
  return true;
}

std::vector<std::string> InflorescencePresetNames() {
  std::vector<std::string> names;
  for (const Preset& p : Presets()) names.push_back(p.name);
  return names;
}

std::string InflorescencePresetSummary(const std::string& name) {
  for (const Preset& p : Presets()) {
    if (name == p.name) return p.summary;
  }
  return "";
}

bool InflorescencePreset(const std::string& name_in,
                         InflorescencePattern* pattern) {
  const std::string name = name_in == "capitulum" ? "head" : name_in;
  for (const Preset& p : Presets()) {
    if (name == p.name) {
      InflorescencePattern out;
      out.name = p.name;
      p.make(&out);
      *pattern = out;
      return true;
    }
  }
  return false;
}

}  // namespace inflorescence
}  // namespace plantkit
