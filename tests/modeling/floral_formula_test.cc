#include "plantkit/modeling/flower/floral_formula.h"

#include <gtest/gtest.h>

namespace plantkit {
namespace flower {
namespace {

FloralDiagram Parse(const std::string& formula) {
  FloralDiagram d;
  const Status s = ParseFloralFormula(formula, &d);
  EXPECT_TRUE(s.ok()) << formula << ": " << s.message();
  return d;
}

int ErrorColumn(const std::string& formula, std::string* message = nullptr) {
  FloralDiagram d;
  FormulaError e;
  const Status s = ParseFloralFormula(formula, &d, &e);
  EXPECT_FALSE(s.ok()) << formula;
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  if (message) *message = s.message();
  return e.column;
}

TEST(FloralFormula, LilyTepalsInTwoWhorlsAndAFusedGynoecium) {
  const FloralDiagram d = Parse("* P3+3 A3+3 G(3)");
  ASSERT_EQ(d.whorls.size(), 5u);
  EXPECT_EQ(d.symmetry, Symmetry::kRadial);
  EXPECT_EQ(d.ovary, OvaryPosition::kSuperior);
  for (int i : {0, 1}) {
    EXPECT_EQ(d.whorls[i].kind, OrganKind::kPetal);
    EXPECT_TRUE(d.whorls[i].tepal);
    EXPECT_EQ(d.whorls[i].count, 3);
  }
  EXPECT_EQ(d.whorls[2].kind, OrganKind::kStamen);
  EXPECT_EQ(d.whorls[3].kind, OrganKind::kStamen);
  EXPECT_EQ(d.whorls[4].kind, OrganKind::kPistil);
  EXPECT_TRUE(d.whorls[4].connate);
  EXPECT_EQ(d.whorls[4].count, 3);
  const DiagramLayout layout = LayoutFloralDiagram(d);
  // Fig. 1 of Ijiri et al.: 1 pistil, 6 stamens, 6 petals.
  EXPECT_EQ(layout.CountOrgans(OrganKind::kPetal), 6);
  EXPECT_EQ(layout.CountOrgans(OrganKind::kStamen), 6);
  EXPECT_EQ(layout.CountOrgans(OrganKind::kPistil), 1);
}

TEST(FloralFormula, ButtercupIndefiniteStamensAndCarpels) {
  const FloralDiagram d = Parse("* K5 C5 A∞ G∞");
  ASSERT_EQ(d.whorls.size(), 4u);
  EXPECT_EQ(d.whorls[2].layout, WhorlLayout::kIndefinite);
  EXPECT_EQ(d.whorls[3].layout, WhorlLayout::kIndefinite);
  const DiagramLayout layout = LayoutFloralDiagram(d);
  EXPECT_EQ(layout.CountOrgans(OrganKind::kSepal), 5);
  EXPECT_EQ(layout.CountOrgans(OrganKind::kPetal), 5);
  EXPECT_GT(layout.CountOrgans(OrganKind::kStamen), 20);
  EXPECT_GT(layout.CountOrgans(OrganKind::kPistil), 5);
}

TEST(FloralFormula, AppleInferiorOvaryInEveryNotation) {
  for (const char* f : {"* K5 C5 A∞ ^G(5)", "* K5 C5 A∞ Ḡ(5)",
                        "* K5 C5 A∞ G\u0305(5)", "* K5 C5 A∞ G\u0304(5)"}) {
    const FloralDiagram d = Parse(f);
    EXPECT_EQ(d.ovary, OvaryPosition::kInferior) << f;
    const DiagramLayout layout = LayoutFloralDiagram(d);
    EXPECT_EQ(layout.CountOrgans(OrganKind::kPistil), 1) << f;
    EXPECT_EQ(d.whorls.back().count, 5) << f;
  }
  EXPECT_EQ(Parse("K5 C5 A10 _G1").ovary, OvaryPosition::kSuperior);
  EXPECT_EQ(Parse("K5 C5 A10 G\u03321").ovary, OvaryPosition::kSuperior);
  EXPECT_EQ(Parse("K5 C5 A10 -G2").ovary, OvaryPosition::kHalfInferior);
}

TEST(FloralFormula, FusedCorollaAndAdnateStamens) {
  // Campanula: calyx and corolla fused, stamens free.
  FloralDiagram d = Parse("* K(5) C(5) A5 Ḡ(3)");
  EXPECT_TRUE(d.whorls[0].connate);
  EXPECT_TRUE(d.whorls[1].connate);
  EXPECT_FALSE(d.whorls[2].connate);
  EXPECT_EQ(d.whorls[2].adnate_to, -1);
  // Primula: stamens borne on the corolla tube, both notations.
  for (const char* f : {"* K(5) [C(5) A5] G(5)", "* K(5) C(5)_A5 G(5)"}) {
    d = Parse(f);
    ASSERT_EQ(d.whorls.size(), 4u) << f;
    EXPECT_EQ(d.whorls[2].kind, OrganKind::kStamen);
    EXPECT_EQ(d.whorls[2].adnate_to, 1) << f;
  }
}

TEST(FloralFormula, BilateralPeaWithMixedFusion) {
  const FloralDiagram d = Parse("↑ K(5) C1+2+(2) A(9)+1 G1");
  EXPECT_EQ(d.symmetry, Symmetry::kBilateral);
  ASSERT_EQ(d.whorls.size(), 7u);
  EXPECT_EQ(d.whorls[1].count, 1);
  EXPECT_EQ(d.whorls[3].count, 2);
  EXPECT_TRUE(d.whorls[3].connate);
  EXPECT_FALSE(d.whorls[2].connate);
  EXPECT_TRUE(d.whorls[4].connate);
  EXPECT_EQ(d.whorls[4].count, 9);
  EXPECT_EQ(Parse("% K5 C5").symmetry, Symmetry::kBilateral);
}

TEST(FloralFormula, RangesBractsAndAbsentOrgans) {
  const FloralDiagram d = Parse("* Br3 K5 C0 A10-∞ G5-12");
  ASSERT_EQ(d.whorls.size(), 4u);  // C0: no corolla
  EXPECT_EQ(d.whorls[0].kind, OrganKind::kBract);
  EXPECT_EQ(d.whorls[2].layout, WhorlLayout::kIndefinite);
  EXPECT_EQ(d.whorls[2].min_count, 10);
  EXPECT_EQ(d.whorls[2].count, 0);
  EXPECT_EQ(d.whorls[3].min_count, 5);
  EXPECT_EQ(d.whorls[3].count, 12);
  const DiagramLayout layout = LayoutFloralDiagram(d);
  EXPECT_GE(layout.CountOrgans(OrganKind::kStamen), 10);
  EXPECT_GE(layout.CountOrgans(OrganKind::kPistil), 5);
  EXPECT_LE(layout.CountOrgans(OrganKind::kPistil), 12);
}

TEST(FloralFormula, ErrorsNameTheColumn) {
  std::string m;
  EXPECT_EQ(ErrorColumn("K5 X3", &m), 4);
  EXPECT_NE(m.find("column 4"), std::string::npos) << m;
  EXPECT_NE(m.find("'X'"), std::string::npos) << m;
  EXPECT_EQ(ErrorColumn("K5 C", &m), 5);
  EXPECT_NE(m.find("end of the formula"), std::string::npos) << m;
  EXPECT_EQ(ErrorColumn("K5 C(5"), 7);
  EXPECT_EQ(ErrorColumn("K5 C(5))"), 8);
  // Columns count code points, not bytes: '∞' is one column.
  EXPECT_EQ(ErrorColumn("A∞ Gx"), 5);
  EXPECT_EQ(ErrorColumn("G(∞)"), 3);
  EXPECT_EQ(ErrorColumn("K5 C5 A5_K5"), 10);  // sepals cannot sit on stamens
  EXPECT_EQ(ErrorColumn("K5 ^C5"), 5);        // ovary mark before C
  EXPECT_EQ(ErrorColumn("K5 [C5]"), 7);       // a group needs two organs
  EXPECT_EQ(ErrorColumn("K5 [C5 [A5]]"), 8);
  EXPECT_EQ(ErrorColumn("K5C5"), 3);
  EXPECT_EQ(ErrorColumn("K100001"), 2);
  EXPECT_EQ(ErrorColumn("K5 C3-2"), 7);
  EXPECT_EQ(ErrorColumn("C0"), 1);  // no organ at all
  EXPECT_EQ(ErrorColumn(""), 1);
  EXPECT_EQ(ErrorColumn("*"), 2);
  EXPECT_EQ(ErrorColumn("K5 \xFF"), 4);  // invalid UTF-8
  EXPECT_EQ(ErrorColumn("K5 C5 A5 ^G3 _G2"), 14);
  EXPECT_EQ(ErrorColumn("K5 C5 A\u03053"), 8);
}

TEST(FloralFormula, FormulaOfADiagramParsesBackToTheSameWhorls) {
  for (const char* f : {"* P3+3 A3+3 G(3)", "* K5 C5 A∞ G∞", "* K5 C5 A∞ ^G(5)",
                        "↑ K(5) C(5)_A5 G(2)", "* K4 C4 A2+4 G(2)"}) {
    const FloralDiagram a = Parse(f);
    const std::string text = FloralFormulaOf(a);
    const FloralDiagram b = Parse(text);
    ASSERT_EQ(a.whorls.size(), b.whorls.size()) << f << " -> " << text;
    EXPECT_EQ(a.symmetry, b.symmetry);
    EXPECT_EQ(a.ovary, b.ovary) << text;
    for (size_t i = 0; i < a.whorls.size(); ++i) {
      EXPECT_EQ(a.whorls[i].kind, b.whorls[i].kind) << text;
      EXPECT_EQ(a.whorls[i].count, b.whorls[i].count) << text;
      EXPECT_EQ(a.whorls[i].layout, b.whorls[i].layout) << text;
      EXPECT_EQ(a.whorls[i].connate, b.whorls[i].connate) << text;
      EXPECT_EQ(a.whorls[i].adnate_to, b.whorls[i].adnate_to) << text;
      EXPECT_EQ(a.whorls[i].tepal, b.whorls[i].tepal) << text;
    }
  }
}

}  // namespace
}  // namespace flower
}  // namespace plantkit
