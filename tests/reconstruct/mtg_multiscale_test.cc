// The multiscale decomposition of an MTG (plant, axes, growth units ...) and
// every feature read survive MTG -> PlantGraph -> MTG: the written file is
// compared with the original document vertex by vertex, both parsed by the
// same reader, with expectations computed from the original file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include "common/test_util.h"
#include "plantkit/data_formats/mtg.h"
#include "plantkit/reconstruct/plant_from_mtg.h"

namespace plantkit {
namespace {

// A name for each vertex that a rewrite keeps whatever its line order.
// Labels repeat (agraf names units by year: many "B95"), so a vertex of the
// finest scale is named by its parent's name, the edge, its complex's label
// and its own ("...<[U94]E35+[D94]E1"), a coarser vertex by its first
// component of the finest scale, and one without components by its parent
// or complex.
std::vector<std::string> Keys(const MtgDocument& doc) {
  const int n = static_cast<int>(doc.vertices.size());
  int finest = 0;
  for (const MtgVertex& v : doc.vertices) finest = std::max(finest, v.scale);
  std::vector<std::string> keys(n);
  std::vector<int> first(n, -1);
  for (int v = 0; v < n; ++v) {
    const MtgVertex& x = doc.vertices[v];
    if (x.scale != finest) continue;
    std::string path;
    for (int c = x.complex; c >= 0; c = doc.vertices[c].complex) {
      if (first[c] < 0) first[c] = v;
      if (path.empty() || x.parent < 0) path = doc.vertices[c].label + path;
      if (x.parent >= 0) break;  // the parent's name holds the rest
    }
    keys[v] = (x.parent >= 0 ? keys[x.parent] + ToString(x.edge) : "/") + "[" +
              path + "]" + x.label;
  }
  for (int v = 0; v < n; ++v) {
    const MtgVertex& x = doc.vertices[v];
    if (x.scale == finest) continue;
    if (first[v] >= 0) {
      keys[v] = std::to_string(x.scale) + x.label + "@" + keys[first[v]];
    } else if (x.parent >= 0) {
      keys[v] = keys[x.parent] + ToString(x.edge) + x.label;
    } else {
      keys[v] = (x.complex >= 0 ? keys[x.complex] : "") + "/" + x.label;
    }
  }
  return keys;
}

std::map<std::string, int> KeyIndex(const MtgDocument& doc) {
  const std::vector<std::string> keys = Keys(doc);
  std::map<std::string, int> index;
  for (size_t v = 0; v < keys.size(); ++v) {
    index.emplace(keys[v], static_cast<int>(v));
  }
  return index;
}

std::map<std::string, int> CountBySymbol(const MtgDocument& doc) {
  std::map<std::string, int> counts;
  for (const MtgVertex& v : doc.vertices) ++counts[v.symbol];
  return counts;
}

bool HasPoint(const MtgVertex& v) {
  return v.features.count("XX") && v.features.count("YY") &&
         v.features.count("ZZ");
}

// How a rewrite may differ from the original, counted by the comparison.
struct Differences {
  int compared = 0;         // feature values of the original found and compared
  int positions_added = 0;  // XX YY ZZ written where the file had none
  int position_sources = 0;  // PositionSource written (not measured)
  std::map<std::string, int> position_source_counts;
};

// Every vertex of `original` is in `written` with the same scale, complex,
// parent and edge; features equal as text, except XX YY ZZ (same number, the
// same unit here) and the diameter (`diameter` of the original, in
// `diameter_mm` mm per unit, written as Diameter in mm).
void ExpectSameDocument(const MtgDocument& original,
                        const MtgDocument& written,
                        const std::string& diameter,
                        double diameter_mm,
                        Differences* diff) {
  ASSERT_EQ(written.vertices.size(), original.vertices.size());
  const std::vector<std::string> keys = Keys(original);
  const std::vector<std::string> written_keys = Keys(written);
  const std::map<std::string, int> index = KeyIndex(written);
  ASSERT_EQ(index.size(), written.vertices.size()) << "keys are not unique";
  ASSERT_EQ(KeyIndex(original).size(), original.vertices.size());
  static const std::set<std::string> kWriterColumns = {
      "XX", "YY", "ZZ", "Diameter", "BranchType", "PositionSource"};
  for (size_t v = 0; v < original.vertices.size(); ++v) {
    const MtgVertex& a = original.vertices[v];
    const auto it = index.find(keys[v]);
    ASSERT_NE(it, index.end()) << keys[v] << " (line " << a.line << ")";
    const MtgVertex& b = written.vertices[it->second];
    const std::string at = keys[v] + " (line " + std::to_string(a.line) +
                           " -> " + std::to_string(b.line) + ")";
    EXPECT_EQ(b.scale, a.scale) << at;
    EXPECT_EQ(b.symbol, a.symbol) << at;
    EXPECT_EQ(b.edge, a.edge) << at;
    if (a.parent >= 0 && b.parent >= 0) {
      EXPECT_EQ(written_keys[b.parent], keys[a.parent]) << at;
    } else {
      EXPECT_EQ(b.parent, a.parent) << at;
    }
    for (const auto& [name, value] : a.features) {
      ++diff->compared;
      if (name == "XX" || name == "YY" || name == "ZZ") {
        ASSERT_TRUE(b.features.count(name)) << at << " " << name;
        EXPECT_NEAR(std::stod(b.features.at(name)), std::stod(value), 1e-9)
            << at << " " << name;
      } else if (name == diameter) {
        if (std::stod(value) <= 0.0) {
          // 0 means not measured: the reader keeps no diameter.
          EXPECT_FALSE(b.features.count("Diameter")) << at;
          continue;
        }
        ASSERT_TRUE(b.features.count("Diameter")) << at;
        EXPECT_NEAR(std::stod(b.features.at("Diameter")),
                    std::stod(value) * diameter_mm, 1e-9)
            << at;
      } else {
        ASSERT_TRUE(b.features.count(name)) << at << " " << name;
        EXPECT_EQ(b.features.at(name), value) << at << " " << name;
      }
    }
    for (const auto& [name, value] : b.features) {
      if (a.features.count(name)) continue;
      if (!kWriterColumns.count(name)) {
        ADD_FAILURE() << at << ": feature " << name << " = " << value
                      << " is not in the original";
      }
      if (name == "XX") ++diff->positions_added;
      if (name == "PositionSource") {
        ++diff->position_sources;
        ++diff->position_source_counts[value];
      }
    }
  }
}

TEST(MtgMultiscaleTest, AgrafKeepsEveryVertexOfEveryScaleAndEveryFeature) {
  MtgDocument doc;
  ASSERT_TRUE(ReadMtg(testing::DataPath("mtg/agraf.mtg"), &doc).ok());
  // Counted from the file by the reader, not written down from elsewhere;
  // the constants are what the reference notes and issue 8 say.
  const std::map<std::string, int> counts = CountBySymbol(doc);
  const std::map<std::string, int> expected = {
      {"P", 1},   {"U", 79},   {"B", 200}, {"W", 25},
      {"D", 180}, {"E", 2971}, {"F", 23}};
  EXPECT_EQ(counts, expected);
  int coarse = 0, without_point_on_axis = 0;
  for (const MtgVertex& v : doc.vertices) coarse += v.scale < 3;

  PlantFromMtgOptions options;
  options.keep_unplaced_axes = true;
  PlantGraph graph;
  PlantFromMtgSummary summary;
  Status status = PlantGraphFromMtg(doc, options, &graph, &summary);
  ASSERT_TRUE(status.ok()) << status.ToString();
  std::string why;
  ASSERT_TRUE(graph.IsValid(&why)) << why;
  // Every coarse vertex is a complex, in file order; every node names the
  // complex of its vertex.
  EXPECT_EQ(coarse, 485);
  ASSERT_EQ(summary.complexes, coarse);
  ASSERT_EQ(static_cast<int>(graph.complexes().size()), coarse);
  {
    int c = 0;
    for (const MtgVertex& v : doc.vertices) {
      if (v.scale >= 3) continue;
      EXPECT_EQ(graph.complexes()[c].label, v.label);
      EXPECT_EQ(graph.complexes()[c].scale, v.scale);
      ++c;
    }
  }
  for (int i = 1; i < graph.size(); ++i) {
    const MtgVertex& v = doc.vertices[summary.vertex_of_node[i]];
    ASSERT_GE(graph.node(i).complex, 0) << i;
    EXPECT_EQ(graph.complexes()[graph.node(i).complex].label,
              doc.vertices[v.complex].label)
        << i;
  }
  // The 57 vertices on axes without any point (23 flowers, 34 internodes)
  // are kept, flagged unplaced, not dropped.
  for (int i = 1; i < graph.size(); ++i) {
    without_point_on_axis +=
        graph.node(i).position_source == PositionSource::kUnplaced;
  }
  EXPECT_EQ(summary.unplaced, 0);
  EXPECT_EQ(summary.collapsed, 57);
  EXPECT_EQ(without_point_on_axis, 57);
  EXPECT_EQ(graph.size(), 1 + counts.at("E") + counts.at("F"));

  // Kept in the build tree for a check with other readers (OpenAlea).
  const std::string path =
      testing::TempDir("mtg_multiscale_agraf") + "/agraf_rewritten.mtg";
  ASSERT_TRUE(WriteMtg(path, graph).ok());
  const std::string text = MtgToString(graph);
  MtgDocument back;
  status = ParseMtg(text, "agraf_written.mtg", &back);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(CountBySymbol(back), counts);
  Differences diff;
  // agraf's TopDia is in tenths of mm (agraf.drf); the writer's Diameter mm.
  ExpectSameDocument(doc, back, "TopDia", 0.1, &diff);
  size_t values = 0;
  for (const MtgVertex& v : doc.vertices) values += v.features.size();
  EXPECT_EQ(diff.compared, static_cast<int>(values));
  EXPECT_GT(values, 10000u);
  // Positions that were not measured are flagged, not written as measured;
  // nodes placed at the point a growth unit gives for its insertion
  // (kBranchBase) are the only ones that gain XX YY ZZ.
  EXPECT_EQ(diff.positions_added, summary.from_branch_base);
  EXPECT_EQ(diff.position_source_counts["unplaced"], 57);
  EXPECT_EQ(diff.position_source_counts["interpolated"], summary.interpolated);
  EXPECT_EQ(diff.position_source_counts["extrapolated"], summary.extrapolated);
  // OpenAlea's reader brackets only '+' and '/' lines opened one column
  // right and never returns after a '<' one: every '<' continues its column
  // ('^<').
  int bare_successor_lines = 0;
  for (size_t at = text.find("\nMTG:\n"); at != std::string::npos;
       at = text.find('\n', at + 1)) {
    size_t c = at + 1;
    while (c < text.size() && text[c] == '\t') ++c;
    bare_successor_lines += c < text.size() && text[c] == '<';
  }
  EXPECT_EQ(bare_successor_lines, 0);
  // Linear: one line per vertex, and few topology columns.
  const size_t lines = std::count(text.begin(), text.end(), '\n');
  EXPECT_LT(lines, doc.vertices.size() + 200);
  const MtgFeature* xx = back.FindFeature("XX");
  ASSERT_NE(xx, nullptr);
  EXPECT_LE(xx->column, 16);
  std::cout << "[ INFO     ] agraf rewritten (" << path
            << "): " << back.vertices.size() << " vertices, " << lines
            << " lines, " << xx->column << " topology columns, " << text.size()
            << " bytes, " << diff.compared << " feature values compared; "
            << summary.from_branch_base << " branch-base points, "
            << summary.interpolated << " interpolated, " << summary.extrapolated
            << " extrapolated, " << summary.collapsed << " unplaced\n";

  // And the rewrite reads back as the same plant with the same complexes.
  PlantGraph again;
  PlantFromMtgSummary summary2;
  status = PlantGraphFromMtg(back, options, &again, &summary2);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(again.size(), graph.size());
  EXPECT_EQ(summary2.collapsed, 57);
  ASSERT_EQ(again.complexes().size(), graph.complexes().size());
  EXPECT_LT((again.node(0).position - graph.node(0).position).norm(), 1e-12);
  EXPECT_NEAR(again.node(0).radius, graph.node(0).radius, 1e-12);
  EXPECT_NEAR(again.TotalLength(), graph.TotalLength(), 1e-6);
  // Complexes by the name of their vertex (complexes are the coarse
  // vertices in file order): same point, radius, features, parent and edge.
  auto by_key = [](const MtgDocument& d) {
    const std::vector<std::string> k = Keys(d);
    std::vector<std::string> key;
    for (size_t v = 0; v < d.vertices.size(); ++v) {
      if (d.vertices[v].scale < 3) key.push_back(k[v]);
    }
    std::map<std::string, int> index;
    for (size_t c = 0; c < key.size(); ++c) index[key[c]] = c;
    return std::make_pair(key, index);
  };
  const auto [key_a, index_a] = by_key(doc);
  const auto [key_b, index_b] = by_key(back);
  ASSERT_EQ(index_a.size(), graph.complexes().size());
  ASSERT_EQ(index_b.size(), again.complexes().size());
  int with_point = 0, with_features = 0;
  for (const auto& [key, ia] : index_a) {
    ASSERT_TRUE(index_b.count(key)) << key;
    const PlantComplex& a = graph.complexes()[ia];
    const PlantComplex& b = again.complexes()[index_b.at(key)];
    EXPECT_EQ(a.label, b.label) << key;
    EXPECT_EQ(a.features, b.features) << key;
    EXPECT_EQ(a.edge, b.edge) << key;
    EXPECT_EQ(a.parent < 0 ? "" : key_a[a.parent],
              b.parent < 0 ? "" : key_b[b.parent])
        << key;
    EXPECT_EQ(a.complex < 0 ? "" : key_a[a.complex],
              b.complex < 0 ? "" : key_b[b.complex])
        << key;
    ASSERT_EQ(a.position.has_value(), b.position.has_value()) << key;
    if (a.position) {
      EXPECT_LT((*a.position - *b.position).norm(), 1e-9) << key;
      ++with_point;
    }
    EXPECT_NEAR(a.radius, b.radius, 1e-9) << key;
    with_features += !a.features.empty() || a.position.has_value();
  }
  // Issue 8: 85 of the 484 growth units carry features.
  EXPECT_EQ(with_features, 85);
  std::cout << "[ INFO     ] agraf complexes: " << index_a.size() << ", "
            << with_point << " with XX YY ZZ, " << with_features
            << " with features\n";
}

TEST(MtgMultiscaleTest, AgrafLeftOutVerticesAreCountedByDefault) {
  // Without keep_unplaced_axes the 57 are left out, but counted by reason;
  // their complexes are still kept (and written as complexes without
  // components).
  MtgDocument doc;
  ASSERT_TRUE(ReadMtg(testing::DataPath("mtg/agraf.mtg"), &doc).ok());
  PlantGraph graph;
  PlantFromMtgSummary summary;
  ASSERT_TRUE(
      PlantGraphFromMtg(doc, PlantFromMtgOptions(), &graph, &summary).ok());
  EXPECT_EQ(summary.unplaced, 57);
  int counted = 0;
  for (const auto& kv : summary.unplaced_reasons) counted += kv.second;
  EXPECT_EQ(counted, 57);
  EXPECT_EQ(summary.complexes, 485);
  MtgDocument back;
  ASSERT_TRUE(ParseMtg(MtgToString(graph), "w.mtg", &back).ok());
  std::map<std::string, int> counts = CountBySymbol(back);
  EXPECT_EQ(counts["U"] + counts["B"] + counts["W"] + counts["D"], 484);
  EXPECT_EQ(counts["E"] + counts["F"], 2994 - 57);
}

// Four scales (plant, axes, growth units, internodes), a branch starting a
// new axis in a new unit, units without internodes after a branch's unit and
// after the trunk's last one, and features on every scale.
const char kSmall[] =
    "# units: mm\n"
    "CODE:\tFORM-A\n"
    "CLASSES:\n"
    "SYMBOL\tSCALE\tDECOMPOSITION\tINDEXATION\tDEFINITION\n"
    "$\t0\tFREE\tFREE\tIMPLICIT\n"
    "P\t1\tCONNECTED\tFREE\tEXPLICIT\n"
    "A\t2\tFREE\tFREE\tEXPLICIT\n"
    "U\t3\tFREE\tFREE\tEXPLICIT\n"
    "E\t4\tNONE\tFREE\tEXPLICIT\n"
    "DESCRIPTION:\n"
    "LEFT\tRIGHT\tRELTYPE\tMAX\n"
    "FEATURES:\n"
    "NAME\tTYPE\n"
    "XX\tREAL\n"
    "YY\tREAL\n"
    "ZZ\tREAL\n"
    "TopDia\tREAL\n"
    "note\tSTRING\n"
    "nb\tINT\n"
    "MTG:\n"
    "ENTITY-CODE\t\t\tXX\tYY\tZZ\tTopDia\tnote\tnb\n"
    "/P1\t\t\t\t\t\t\tplant\t1\n"
    "^/A1\t\t\t\t\t\t\ttrunk\t\n"
    "^/U1\t\t\t0\t0\t0\t12\tgu\t3\n"
    "^/E1\t\t\t0\t0\t10\t11\t\t\n"
    "^<E2\t\t\t0\t0\t20\t10\t\t7\n"
    "\t+A2/U1/E1\t\t5\t0\t25\t4\tside\t\n"
    "\t^<E2\t\t10\t0\t30\t3\t\t\n"
    "\t^<U2\t\t\t\t\t\tghost\t\n"
    "^<U2\t\t\t\t\t\t9.5\tgu\t2\n"
    "^/E1\t\t\t0\t0\t30\t9\t\t\n"
    "^<E2\t\t\t0\t0\t40\t8\t\t\n"
    "^<U3\t\t\t\t\t\t\tbud\t\n";

TEST(MtgMultiscaleTest, HandWrittenFourScalesRoundTrip) {
  MtgDocument doc;
  Status status = ParseMtg(kSmall, "small.mtg", &doc);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(doc.vertices.size(), 14u);
  PlantGraph graph;
  PlantFromMtgSummary summary;
  status = PlantGraphFromMtg(doc, PlantFromMtgOptions(), &graph, &summary);
  ASSERT_TRUE(status.ok()) << status.ToString();
  EXPECT_EQ(summary.scale, 4);
  EXPECT_EQ(graph.size(), 7);       // the root and 6 internodes
  ASSERT_EQ(summary.complexes, 8);  // P1, A1, U1..U3, A2 with U1, U2
  const PlantComplex& u1 = graph.complexes()[2];
  EXPECT_EQ(u1.label, "U1");
  EXPECT_EQ(u1.scale, 3);
  ASSERT_TRUE(u1.position.has_value());
  EXPECT_TRUE(u1.position->isZero());
  EXPECT_NEAR(u1.radius, 0.006, 1e-12);  // TopDia 12 mm
  EXPECT_EQ(u1.features.at("note"), "gu");
  EXPECT_EQ(u1.features.count("TopDia"), 0u);

  const std::string text = MtgToString(graph);
  MtgDocument back;
  status = ParseMtg(text, "small_written.mtg", &back);
  ASSERT_TRUE(status.ok()) << status.ToString() << "\n" << text;
  Differences diff;
  ExpectSameDocument(doc, back, "TopDia", 1.0, &diff);
  EXPECT_EQ(diff.compared, 40);
  EXPECT_EQ(diff.positions_added, 0);
  EXPECT_EQ(diff.position_sources, 0);
  // The classes keep their scales.
  for (const char* s : {"P", "A", "U", "E"}) {
    ASSERT_NE(back.FindClass(s), nullptr) << s << "\n" << text;
    EXPECT_EQ(back.FindClass(s)->scale, doc.FindClass(s)->scale) << s;
  }
  // Written twice, the same text: nothing drifts.
  PlantGraph again;
  ASSERT_TRUE(
      PlantGraphFromMtg(back, PlantFromMtgOptions(), &again, nullptr).ok());
  EXPECT_EQ(MtgToString(again), text);
}

TEST(MtgMultiscaleTest, ComplexesThatCannotBeWrittenFallBackToOneScale) {
  // A node without a complex while others have one: the writer cannot put it
  // in the decomposition and writes the plant and its nodes only.
  PlantGraph g;
  g.AddRoot({0, 0, 0}, 0.01);
  const int a = g.AddNode(0, EdgeType::kSuccessor, {0, 0, 0.1}, 0.005);
  g.AddNode(a, EdgeType::kSuccessor, {0, 0, 0.2}, 0.004);
  PlantComplex plant;
  plant.scale = 1;
  plant.label = "P1";
  const int p = g.AddComplex(plant);
  PlantComplex unit;
  unit.scale = 2;
  unit.label = "U1";
  unit.complex = p;
  g.mutable_node(a).complex = g.AddComplex(unit);
  MtgDocument back;
  const std::string text = MtgToString(g);
  ASSERT_TRUE(ParseMtg(text, "f.mtg", &back).ok()) << text;
  EXPECT_EQ(back.vertices.size(), 3u);
  EXPECT_EQ(back.FindClass("U"), nullptr);
  EXPECT_EQ(MtgComplexesNotWritten(g), "node 2 has no complex of scale 2");
  // With every node in the unit it is written.
  g.mutable_node(2).complex = g.mutable_node(a).complex;
  EXPECT_EQ(MtgComplexesNotWritten(g), "");
  ASSERT_TRUE(ParseMtg(MtgToString(g), "f.mtg", &back).ok());
  ASSERT_EQ(back.vertices.size(), 4u);
  EXPECT_EQ(back.vertices[1].label, "U1");
  EXPECT_EQ(back.vertices[2].complex, 1);
  EXPECT_EQ(back.vertices[3].parent, 2);
}

}  // namespace
}  // namespace plantkit
