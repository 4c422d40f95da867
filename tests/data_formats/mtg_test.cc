#include "plantkit/data_formats/mtg.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "common/test_util.h"
#include "plantkit/data_formats/atomic_file.h"

namespace plantkit {
namespace {

// A FORM-A header with the given classes/features rows (TAB separated).
std::string Header(const std::string& classes, const std::string& features) {
  return "CODE:\tFORM-A\n"
         "CLASSES:\n"
         "SYMBOL\tSCALE\tDECOMPOSITION\tINDEXATION\tDEFINITION\n"
         "$\t0\tFREE\tFREE\tIMPLICIT\n" +
         classes +
         "DESCRIPTION:\n"
         "LEFT\tRIGHT\tRELTYPE\tMAX\n"
         "FEATURES:\n"
         "NAME\tTYPE\n" +
         features + "MTG:\n";
}

int Find(const MtgDocument& doc, const std::string& label, int nth = 0) {
  for (int i = 0; i < static_cast<int>(doc.vertices.size()); ++i) {
    if (doc.vertices[i].label == label && nth-- == 0) return i;
  }
  return -1;
}

std::string ParentLabel(const MtgDocument& doc, int v) {
  const int p = doc.vertices[v].parent;
  return p < 0 ? "-" : doc.vertices[p].label;
}

Status Parse(const std::string& text, MtgDocument* doc) {
  return ParseMtg(text, "bad.mtg", doc);
}

// ---------------------------------------------------------------- agraf

TEST(MtgReaderTest, AgrafCountsMatchTheReferenceNotes) {
  MtgDocument doc;
  const Status status = ReadMtg(testing::DataPath("mtg/agraf.mtg"), &doc);
  ASSERT_TRUE(status.ok()) << status.ToString();
  // mtg.md §3 / data README: 3,479 vertices (P1, U79, B200, D180, W25,
  // E2,971, F23), 836 with XX/YY/ZZ.
  EXPECT_EQ(doc.vertices.size(), 3479u);
  std::map<std::string, int> by_class;
  int with_xyz = 0;
  for (const MtgVertex& v : doc.vertices) {
    ++by_class[v.symbol];
    if (v.features.count("XX") && v.features.count("YY") &&
        v.features.count("ZZ")) {
      ++with_xyz;
    }
  }
  EXPECT_EQ(with_xyz, 836);
  EXPECT_EQ(by_class["P"], 1);
  EXPECT_EQ(by_class["U"], 79);
  EXPECT_EQ(by_class["B"], 200);
  EXPECT_EQ(by_class["D"], 180);
  EXPECT_EQ(by_class["W"], 25);
  EXPECT_EQ(by_class["E"], 2971);
  EXPECT_EQ(by_class["F"], 23);

  EXPECT_EQ(doc.code, "FORM-A");
  EXPECT_EQ(doc.classes.size(), 8u);  // $ P B U W D E F
  ASSERT_NE(doc.FindClass("U"), nullptr);
  EXPECT_EQ(doc.FindClass("U")->scale, 2);
  EXPECT_EQ(doc.FindClass("E")->scale, 3);
  EXPECT_EQ(doc.description.size(), 8u);
  ASSERT_EQ(doc.features.size(), 14u);
  EXPECT_EQ(doc.features[0].name, "dist");
  EXPECT_EQ(doc.features[1].name, "XX");
  EXPECT_EQ(doc.features[1].type, "REAL");
  // 8 topology cells before the first feature (mtg.md §1.3).
  EXPECT_EQ(doc.features[0].column, 8);
  EXPECT_EQ(doc.features[13].name, "bidon");
  EXPECT_EQ(doc.features[13].column, 21);
  ASSERT_FALSE(doc.comments.empty());
  EXPECT_EQ(doc.comments[0].first, 1);
  EXPECT_NE(doc.comments[0].second.find("Pommier Melgueil Braeburn13"),
            std::string::npos);
  EXPECT_EQ(doc.MaxScale(), 3);
}

TEST(MtgReaderTest, AgrafRangesCrossScaleEdgesAndColumns) {
  MtgDocument doc;
  ASSERT_TRUE(ReadMtg(testing::DataPath("mtg/agraf.mtg"), &doc).ok());
  // Line 49 "/P1", line 50 "^/U94", line 51 "^/E1<<E35" with the features of
  // E35 only.
  EXPECT_EQ(doc.vertices[0].label, "P1");
  EXPECT_EQ(doc.vertices[0].line, 49);
  EXPECT_EQ(doc.vertices[1].label, "U94");
  EXPECT_EQ(doc.vertices[1].complex, 0);
  EXPECT_EQ(doc.vertices[1].features.at("XX"), "0");
  EXPECT_EQ(doc.vertices[1].features.at("TopDia"), "375");
  for (int i = 2; i <= 35; ++i) {
    EXPECT_EQ(doc.vertices[i].label, "E" + std::to_string(i - 1));
    EXPECT_EQ(doc.vertices[i].index, i - 1);
    EXPECT_EQ(doc.vertices[i].line, 51);
    EXPECT_EQ(doc.vertices[i].complex, 1);
    EXPECT_TRUE(doc.vertices[i].features.empty()) << i;
  }
  const int e35 = 36;
  EXPECT_EQ(doc.vertices[e35].label, "E35");
  EXPECT_EQ(doc.vertices[e35].parent, 35);
  EXPECT_EQ(doc.vertices[e35].edge, MtgEdge::kSuccessor);
  EXPECT_EQ(doc.vertices[e35].features.at("XX"), "-19");
  EXPECT_EQ(doc.vertices[e35].features.at("ZZ"), "825");
  EXPECT_EQ(doc.vertices[e35].features.at("dist"), "825");
  // Line 52 "\t+D94/E1": D94 is borne by U94 (derived coarse edge) and its E1
  // by E35 (the finest-scale edge).
  const int d94 = Find(doc, "D94");
  ASSERT_GE(d94, 0);
  EXPECT_EQ(doc.vertices[d94].line, 52);
  EXPECT_EQ(doc.vertices[d94].parent, 1);
  EXPECT_EQ(doc.vertices[d94].edge, MtgEdge::kBranch);
  const int d94_e1 = d94 + 1;
  EXPECT_EQ(doc.vertices[d94_e1].complex, d94);
  EXPECT_EQ(doc.vertices[d94_e1].parent, e35);
  EXPECT_EQ(doc.vertices[d94_e1].edge, MtgEdge::kBranch);
  EXPECT_EQ(doc.vertices[d94_e1].features.at("ZZ"), "844");
  // Line 53 "\t^<B95" continues D94/E1 in the same column: B95 follows D94,
  // and B95/E1 (line 54) follows D94/E1.
  const int b95 = d94 + 2;
  EXPECT_EQ(doc.vertices[b95].label, "B95");
  EXPECT_EQ(doc.vertices[b95].parent, d94);
  EXPECT_EQ(doc.vertices[b95].edge, MtgEdge::kSuccessor);
  EXPECT_EQ(doc.vertices[b95 + 1].line, 54);
  EXPECT_EQ(doc.vertices[b95 + 1].parent, d94_e1);
  EXPECT_EQ(doc.vertices[b95 + 1].edge, MtgEdge::kSuccessor);
  EXPECT_EQ(doc.ComplexAtScale(b95 + 1, 1), 0);
  EXPECT_EQ(doc.ComplexAtScale(b95 + 1, 2), b95);
  // Exactly one vertex of the finest scale has no parent: the trunk's E1.
  int roots = 0;
  for (const MtgVertex& v : doc.vertices) {
    if (v.scale == 3 && v.parent < 0) ++roots;
  }
  EXPECT_EQ(roots, 1);
  // Parents and complexes come first.
  for (int i = 0; i < static_cast<int>(doc.vertices.size()); ++i) {
    EXPECT_LT(doc.vertices[i].parent, i);
    EXPECT_LT(doc.vertices[i].complex, i);
  }
}

TEST(MtgReaderTest, AgrafParsesWellUnder50Milliseconds) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "timing is meaningless under AddressSanitizer";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  GTEST_SKIP() << "timing is meaningless under AddressSanitizer";
#endif
#endif
  std::string text;
  ASSERT_TRUE(ReadFileToString(testing::DataPath("mtg/agraf.mtg"), &text).ok());
  // Processor time, best of 5: the build machine is shared.
  double best_ms = 1e9;
  for (int run = 0; run < 5; ++run) {
    MtgDocument doc;
    const std::clock_t t0 = std::clock();
    ASSERT_TRUE(ParseMtg(text, "agraf.mtg", &doc).ok());
    const std::clock_t t1 = std::clock();
    best_ms = std::min(best_ms, 1000.0 * (t1 - t0) / CLOCKS_PER_SEC);
  }
  std::cout << "[ INFO     ] agraf.mtg parse: best of 5 = " << best_ms
            << " ms (processor time)\n";
  EXPECT_LT(best_ms, 50.0);
}

// ---------------------------------------------------------------- syntax

TEST(MtgReaderTest, SeveralScalesMultiLetterClassesCaretAndRanges) {
  const std::string text =
      Header(
          "Plant\t1\tFREE\tFREE\tEXPLICIT\n"
          "Axe\t2\tFREE\tFREE\tEXPLICIT\n"
          "GU\t3\tFREE\tFREE\tEXPLICIT\n"
          "In\t4\tFREE\tFREE\tEXPLICIT\n",
          "len\tREAL\n") +
      "ENTITY-CODE\t\t\tlen\n"
      "/Plant1/Axe1\t\t\t\n"
      "^/GU1/In1<<In4\t\t\t4.5\n"  // In1..In4, len on In4
      "\t+Axe2/GU1/In1\t\t1\n"     // branch borne by In4
      "\t^<In2++In4\t\t2\n"        // In3 + from In2, In4 + from In3
      "^<GU2/In1\t\t\t7\n";        // GU2 follows GU1, In1 follows In4
  MtgDocument doc;
  const Status status = ParseMtg(text, "scales.mtg", &doc);
  ASSERT_TRUE(status.ok()) << status.ToString();
  // Plant1 Axe1 GU1 In1-4, Axe2 GU1 In1 In2 In3 In4, GU2 In1.
  ASSERT_EQ(doc.vertices.size(), 15u);
  EXPECT_EQ(doc.vertices[0].label, "Plant1");
  EXPECT_EQ(doc.vertices[0].symbol, "Plant");
  EXPECT_EQ(doc.vertices[3].label, "In1");
  EXPECT_EQ(doc.vertices[3].scale, 4);
  const int in4 = Find(doc, "In4");
  EXPECT_EQ(in4, 6);
  EXPECT_EQ(doc.vertices[in4].features.at("len"), "4.5");
  EXPECT_TRUE(doc.vertices[5].features.empty());
  const int axe2 = Find(doc, "Axe2");
  EXPECT_EQ(doc.vertices[axe2].parent, 1);  // derived at scale 2
  EXPECT_EQ(doc.vertices[axe2].edge, MtgEdge::kBranch);
  const int b_in1 = Find(doc, "In1", 1);
  EXPECT_EQ(doc.vertices[b_in1].parent, in4);  // kept at the finest scale
  EXPECT_EQ(doc.vertices[b_in1].edge, MtgEdge::kBranch);
  EXPECT_EQ(doc.vertices[b_in1].features.at("len"), "1");
  // "^<In2++In4": In2 follows In1 of Axe2; In3 and In4 are branches.
  const int b_in2 = Find(doc, "In2", 1);
  EXPECT_EQ(doc.vertices[b_in2].parent, b_in1);
  EXPECT_EQ(doc.vertices[b_in2].edge, MtgEdge::kSuccessor);
  const int b_in3 = Find(doc, "In3", 1);
  EXPECT_EQ(doc.vertices[b_in3].parent, b_in2);
  EXPECT_EQ(doc.vertices[b_in3].edge, MtgEdge::kBranch);
  const int b_in4 = Find(doc, "In4", 1);
  EXPECT_EQ(doc.vertices[b_in4].parent, b_in3);
  EXPECT_EQ(doc.vertices[b_in4].edge, MtgEdge::kBranch);
  EXPECT_EQ(doc.vertices[b_in4].features.at("len"), "2");
  EXPECT_TRUE(doc.vertices[b_in3].features.empty());
  // "^<GU2/In1" in the first column continues the latest code of that column:
  // In4 of Axe1 (line 17), not the branch written in column 2 since. GU2
  // follows GU1; its In1 follows In4.
  const int gu2 = Find(doc, "GU2");
  EXPECT_EQ(ParentLabel(doc, gu2), "GU1");
  EXPECT_EQ(doc.vertices[gu2].parent, 2);
  EXPECT_EQ(doc.vertices[gu2].edge, MtgEdge::kSuccessor);
  EXPECT_EQ(doc.vertices[gu2 + 1].parent, in4);
  EXPECT_EQ(doc.vertices[gu2 + 1].edge, MtgEdge::kSuccessor);
  EXPECT_EQ(doc.vertices[gu2 + 1].line, 20);
}

TEST(MtgReaderTest, CrossScaleEdgeLikeAgraf) {
  const std::string text = Header(
                               "P\t1\tFREE\tFREE\tEXPLICIT\n"
                               "U\t2\tFREE\tFREE\tEXPLICIT\n"
                               "D\t2\tFREE\tFREE\tEXPLICIT\n"
                               "E\t3\tFREE\tFREE\tEXPLICIT\n",
                               "") +
                           "ENTITY-CODE\n"
                           "/P1/U94/E1<<E35\n"
                           "\t+D94/E1\n"
                           "\t^<E2\n";
  MtgDocument doc;
  const Status status = ParseMtg(text, "cross.mtg", &doc);
  ASSERT_TRUE(status.ok()) << status.ToString();
  const int e35 = Find(doc, "E35");
  const int d94 = Find(doc, "D94");
  ASSERT_GE(d94, 0);
  EXPECT_EQ(ParentLabel(doc, d94), "U94");
  EXPECT_EQ(doc.vertices[d94].edge, MtgEdge::kBranch);
  EXPECT_EQ(doc.vertices[d94 + 1].parent, e35);
  EXPECT_EQ(doc.vertices[d94 + 1].complex, d94);
  EXPECT_EQ(doc.vertices[d94 + 2].label, "E2");
  EXPECT_EQ(doc.vertices[d94 + 2].parent, d94 + 1);
  EXPECT_EQ(doc.vertices[d94 + 2].complex, d94);
}

TEST(MtgReaderTest, CrlfLatin1TrailingTabsTopoAndUnknownFeaturesKept) {
  // "Unité de croissance" in Latin-1 (0xE9), CRLF line ends, trailing TABs,
  // a TOPO header, spaces before the colons, and features we do not
  // interpret (Lum1, Note) kept as text.
  std::string text =
      "# Unit\xe9 de croissance, Diam\xe8tres en mm\r\n"
      "CODE :\tFORM-A\t\t\r\n"
      "CLASSES :\r\n"
      "SYMBOL\tSCALE\tDECOMPOSITION\tINDEXATION\tDEFINITION\t\r\n"
      "$\t0\tFREE\tFREE\tIMPLICIT\r\n"
      "P \t1\tFREE\tFREE\tEXPLICIT\r\n"
      "E\t2\tFREE\tFREE\tEXPLICIT\t\t\r\n"
      "\r\n"
      "DESCRIPTION :\t\t\r\n"
      "LEFT\tRIGHT\tRELTYPE\tMAX\r\n"
      "E\tE\t<\t1\r\n"
      "E\tE\t+\t?\r\n"
      "FEATURES :\r\n"
      "NAME\tTYPE\t\t\r\n"
      "XX\tREAL\r\n"
      "Lum1\tINT\r\n"
      "Note\tSTRING\r\n"
      "MTG :\t\r\n"
      "TOPO\t\tXX\tLum1\tNote\t\t\r\n"
      "/P1\t\t\t\t\t\t\r\n"
      "^/E1\t\t1.5\t12\tvert\xe9\t\t\r\n"
      "\t+E1\t-2\t\tcass\xe9\t\r\n";
  MtgDocument doc;
  const Status status = ParseMtg(text, "crlf.mtg", &doc);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(doc.vertices.size(), 3u);
  EXPECT_EQ(doc.vertices[1].features.at("XX"), "1.5");
  EXPECT_EQ(doc.vertices[1].features.at("Lum1"), "12");
  EXPECT_EQ(doc.vertices[1].features.at("Note"), "vert\xe9");
  EXPECT_EQ(doc.vertices[2].features.at("XX"), "-2");
  EXPECT_EQ(doc.vertices[2].features.count("Lum1"), 0u);
  EXPECT_EQ(doc.vertices[2].parent, 1);
  EXPECT_EQ(doc.vertices[2].edge, MtgEdge::kBranch);
  EXPECT_EQ(doc.vertices[2].line, 22);
  ASSERT_EQ(doc.comments.size(), 1u);
  EXPECT_NE(doc.comments[0].second.find("Unit\xe9"), std::string::npos);
}

TEST(MtgReaderTest, DotRangesDatesAndAliases) {
  const std::string text =
      Header(
          "P\t1\tFREE\tFREE\tEXPLICIT\n"
          "U\t2\tFREE\tFREE\tEXPLICIT\n",
          "Alias\tSTRING\nDate\tDD/MM/YY\nn\tINT\n") +
      "ENTITY-CODE\t\tAlias\tDate\tn\n"
      "/P1/U1<.<U3\t\t\t01/05/98\t4\n"  // U2 and U3 both get the features
      "*\t\t\t01/06/98\t6\n"            // a later observation of U3
      "^<U4\t\tA1\t\t\n"                // U4 aliased A1
      "^<U5\n"
      "(A1)+U1\t\t\t\t1\n";  // restart from U4
  MtgDocument doc;
  const Status status = ParseMtg(text, "dots.mtg", &doc);
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(doc.vertices.size(), 7u);
  EXPECT_TRUE(doc.vertices[1].features.empty());  // U1
  EXPECT_EQ(doc.vertices[2].features.at("n"), "4");
  EXPECT_EQ(doc.vertices[3].features.at("n"), "4");
  ASSERT_EQ(doc.vertices[3].observations.size(), 1u);
  EXPECT_EQ(doc.vertices[3].observations[0].at("n"), "6");
  EXPECT_EQ(doc.vertices[3].observations[0].at("Date"), "01/06/98");
  EXPECT_EQ(doc.vertices[6].label, "U1");
  EXPECT_EQ(ParentLabel(doc, 6), "U4");
  EXPECT_EQ(doc.vertices[6].edge, MtgEdge::kBranch);
}

// ---------------------------------------------------------------- errors

struct BadCase {
  const char* what;
  std::string text;
  int line;
  const char* message_part;
};

TEST(MtgReaderTest, BadInputNamesFileAndLine) {
  const std::string classes =
      "P\t1\tFREE\tFREE\tEXPLICIT\nE\t2\tFREE\tFREE\tEXPLICIT\n";
  const std::string ok_head = Header(classes, "n\tINT\n");  // 11 lines
  const std::vector<BadCase> cases = {
      {"missing DESCRIPTION",
       "CODE:\tFORM-A\nCLASSES:\n"
       "SYMBOL\tSCALE\tDECOMPOSITION\tINDEXATION\tDEFINITION\n"
       "$\t0\tFREE\tFREE\tIMPLICIT\nP\t1\tFREE\tFREE\tEXPLICIT\n"
       "FEATURES:\nNAME\tTYPE\nMTG:\nENTITY-CODE\n/P1\n",
       6, "DESCRIPTION"},
      {"missing CODE", "CLASSES:\n", 1, "CODE"},
      {"no MTG section",
       "CODE:\tFORM-A\nCLASSES:\n"
       "SYMBOL\tSCALE\tDECOMPOSITION\tINDEXATION\tDEFINITION\n"
       "$\t0\tFREE\tFREE\tIMPLICIT\nDESCRIPTION:\nLEFT\tRIGHT\tRELTYPE\tMAX\n"
       "FEATURES:\nNAME\tTYPE\n",
       9, "MTG"},
      {"code in a feature column",
       ok_head + "ENTITY-CODE\t\tn\n/P1\n^/E1\t\t3\n\t\t+E2\t\n", 16, "column"},
      {"text in a second topology column",
       ok_head + "ENTITY-CODE\t\tn\n/P1\n^/E1\t<E2\t3\n", 15, "column 2"},
      {"unknown class", ok_head + "ENTITY-CODE\t\tn\n/P1\n^/E1\n^<Q1\n", 16,
       "unknown class"},
      {"malformed INT value", ok_head + "ENTITY-CODE\t\tn\n/P1\n^/E1\t\t12x\n",
       15, "12x"},
      {"malformed REAL value",
       Header(classes, "XX\tREAL\n") + "ENTITY-CODE\t\tXX\n/P1\n^/E1\t\t1,5\n",
       15, "1,5"},
      {"dangling ^", ok_head + "ENTITY-CODE\t\tn\n/P1\n^/E1\n\t^<E2\n", 16,
       "'^'"},
      {"dangling ^ on the first line", ok_head + "ENTITY-CODE\t\tn\n^/P1\n", 14,
       "'^'"},
      {"column without a code to its left",
       ok_head + "ENTITY-CODE\t\t\tn\n/P1\n\t\t+E1\n", 15, "column"},
      {"first code does not start with /", ok_head + "ENTITY-CODE\t\tn\n<P1\n",
       14, "no entity before"},
      {"empty range", ok_head + "ENTITY-CODE\t\tn\n/P1/E5<<E3\n", 14,
       "empty range"},
      {"range across classes", ok_head + "ENTITY-CODE\t\tn\n/P1/E1<<P3\n", 14,
       "'<<P3'"},
      {"value without a feature column",
       ok_head + "ENTITY-CODE\t\tn\n/P1\t\t\t7\n", 14, "no feature name"},
      {"undeclared feature in the header",
       ok_head + "ENTITY-CODE\t\tn\tQQ\n/P1\n", 13, "QQ"},
      {"bad class row",
       "CODE:\tFORM-A\nCLASSES:\n"
       "SYMBOL\tSCALE\tDECOMPOSITION\tINDEXATION\tDEFINITION\n"
       "$\t0\tFREE\tFREE\tIMPLICIT\nP\tone\tFREE\tFREE\tEXPLICIT\n",
       5, "scale"},
      {"unknown feature type", Header(classes, "n\tFLOAT\n"), 11, "FLOAT"},
      {"bad character in a code", ok_head + "ENTITY-CODE\t\tn\n/P1/E1<E2?\n",
       14, "'?'"},
  };
  for (const BadCase& c : cases) {
    MtgDocument doc;
    const Status status = Parse(c.text, &doc);
    EXPECT_FALSE(status.ok()) << c.what;
    EXPECT_EQ(status.code(), StatusCode::kInvalidInput) << c.what;
    const std::string prefix = "bad.mtg:" + std::to_string(c.line) + ": ";
    EXPECT_EQ(status.message().rfind(prefix, 0), 0u)
        << c.what << ": " << status.message();
    EXPECT_NE(status.message().find(c.message_part), std::string::npos)
        << c.what << ": " << status.message();
  }
}

TEST(MtgReaderTest, MissingFileIsNotFound) {
  MtgDocument doc;
  const Status status = ReadMtg("/nonexistent/tree.mtg", &doc);
  EXPECT_EQ(status.code(), StatusCode::kNotFound);
  EXPECT_NE(status.message().find("tree.mtg"), std::string::npos);
}

TEST(MtgReaderTest, HugeRangesAreRejectedNotExpanded) {
  const std::string text =
      Header("P\t1\tFREE\tFREE\tEXPLICIT\nE\t2\tFREE\tFREE\tEXPLICIT\n", "") +
      "ENTITY-CODE\n/P1/E1<<E999999999\n";
  MtgDocument doc;
  const Status status = Parse(text, &doc);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("bad.mtg:13:"), std::string::npos)
      << status.message();
}

// ---------------------------------------------------------------- writer

PlantGraph SmallPlant() {
  PlantGraph g;
  g.AddRoot(Eigen::Vector3d(0.1, -0.2, 0.0), 0.02);
  const int a = g.AddNode(0, EdgeType::kSuccessor, {0.1, -0.2, 0.3}, 0.015);
  const int b = g.AddNode(a, EdgeType::kSuccessor, {0.11, -0.2, 0.55}, 0.01);
  const int c = g.AddNode(a, EdgeType::kBranch, {0.3, -0.2, 0.4}, 0.005,
                          BranchType::kMainBranch);
  g.AddNode(c, EdgeType::kSuccessor, {0.45, -0.21, 0.42}, 0.0,
            BranchType::kMainBranch);
  g.AddNode(c, EdgeType::kBranch, {0.31, 0.0, 0.5}, 0.002,
            BranchType::kLateralBranch);
  g.AddNode(b, EdgeType::kSuccessor, {0.12, -0.2, 0.7}, 0.008);
  g.mutable_node(a).label = "E12";
  g.mutable_node(a).features["dist"] = "300";
  g.mutable_node(c).features["Note"] = "first branch";
  return g;
}

TEST(MtgWriterTest, OutputParsesBackWithCoordinatesInMillimetres) {
  const PlantGraph g = SmallPlant();
  const std::string text = MtgToString(g);
  MtgDocument doc;
  const Status status = ParseMtg(text, "written.mtg", &doc);
  ASSERT_TRUE(status.ok()) << status.ToString() << "\n" << text;
  // The plant plus one vertex per non-root node.
  ASSERT_EQ(doc.vertices.size(), 1u + (g.size() - 1));
  EXPECT_EQ(doc.vertices[0].label, "P1");
  EXPECT_EQ(doc.vertices[0].features.at("XX"), "100");  // root, mm
  EXPECT_EQ(doc.vertices[0].features.at("YY"), "-200");
  EXPECT_EQ(doc.vertices[0].features.at("BottomDiameter"), "40");
  ASSERT_NE(doc.FindFeature("Diameter"), nullptr);
  EXPECT_EQ(doc.FindFeature("dist")->type, "INT");
  EXPECT_EQ(doc.FindFeature("Note")->type, "STRING");
  EXPECT_EQ(doc.vertices[1].label, "E12");
  EXPECT_EQ(doc.vertices[1].features.at("ZZ"), "300");
  EXPECT_EQ(doc.vertices[1].features.at("Diameter"), "30");
  EXPECT_EQ(doc.vertices[1].features.at("dist"), "300");
  EXPECT_EQ(doc.vertices[1].features.at("BranchType"), "trunk");
  // Every written vertex has coordinates; edges follow the graph.
  int branches = 0;
  for (size_t i = 1; i < doc.vertices.size(); ++i) {
    EXPECT_EQ(doc.vertices[i].scale, 2);
    EXPECT_TRUE(doc.vertices[i].features.count("XX"));
    if (doc.vertices[i].edge == MtgEdge::kBranch) ++branches;
  }
  EXPECT_EQ(branches, 2);
  EXPECT_NE(text.find("length_unit=mm"), std::string::npos);
}

TEST(MtgWriterTest, WriteIsAtomicAndRejectsUnwritableFeatures) {
  const std::string dir = testing::TempDir("mtg_writer");
  const std::string path = dir + "/plant.mtg";
  PlantGraph g = SmallPlant();
  ASSERT_TRUE(WriteMtg(path, g).ok());
  std::string text;
  ASSERT_TRUE(ReadFileToString(path, &text).ok());
  EXPECT_EQ(text, MtgToString(g));

  g.mutable_node(2).features["bad"] = "a\tb";
  const std::string bad_path = dir + "/bad.mtg";
  const Status status = WriteMtg(bad_path, g);
  EXPECT_EQ(status.code(), StatusCode::kInvalidInput);
  EXPECT_NE(status.message().find("bad.mtg"), std::string::npos);
  EXPECT_FALSE(std::ifstream(bad_path).good());

  MtgWriteOptions options;
  options.length_unit = "inch";
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("length_unit"), std::string::npos);
  EXPECT_EQ(WriteMtg(dir + "/x.mtg", SmallPlant(), options).code(),
            StatusCode::kInvalidInput);
  EXPECT_EQ(WriteMtg(dir + "/empty.mtg", PlantGraph()).code(),
            StatusCode::kInvalidInput);
}

}  // namespace
}  // namespace plantkit
