// MTG FORM-A reader. Rules follow the AMAPmod manual text (openalea/mtg
// doc/user/syntax.rst) and the behaviour of OpenAlea's io.py Reader on real
// files; see the comments at each rule.

#include "plantkit/data_formats/mtg.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <utility>

#include "plantkit/data_formats/atomic_file.h"
#include "plantkit/data_formats/enum_names.h"
#include "plantkit/data_formats/text_scan.h"

namespace plantkit {

namespace {
constexpr EnumName<MtgEdge> kMtgEdgeNames[] = {
    {MtgEdge::kSuccessor, "<"}, {MtgEdge::kBranch, "+"}, {MtgEdge::kNone, ""}};
}  // namespace

const char* ToString(MtgEdge edge) { return NameOf(kMtgEdgeNames, edge, ""); }

const MtgClass* MtgDocument::FindClass(const std::string& symbol) const {
  for (const MtgClass& c : classes) {
    if (c.symbol == symbol) return &c;
  }
  return nullptr;
}

const MtgFeature* MtgDocument::FindFeature(const std::string& name) const {
  for (const MtgFeature& f : features) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

int MtgDocument::MaxScale() const {
  int max_scale = 0;
  for (const MtgClass& c : classes) max_scale = std::max(max_scale, c.scale);
  return max_scale;
}

std::vector<int> MtgDocument::Components(int v) const {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(vertices.size()); ++i) {
    if (vertices[i].complex == v) out.push_back(i);
  }
  return out;
}

int MtgDocument::ComplexAtScale(int v, int scale) const {
  const int n = static_cast<int>(vertices.size());
  // Complexes always precede their components, so this walk terminates.
  while (v >= 0 && v < n && vertices[v].scale > scale) v = vertices[v].complex;
  if (v < 0 || v >= n || vertices[v].scale != scale) return -1;
  return v;
}

namespace {

// Limits that keep hostile inputs (huge '<<' ranges) from exhausting memory.
constexpr int64_t kMaxRangeLength = 100000;
constexpr size_t kMaxVertices = 1000000;
constexpr int kMaxIndexDigits = 9;

using text::IsBlank;
using text::ParseFiniteDouble;
using text::ParseInt64;
using text::Quote;
using text::Tokens;
using text::Trim;

std::string_view StripComment(std::string_view s) {
  const size_t hash = s.find('#');
  return hash == std::string_view::npos ? s : s.substr(0, hash);
}

std::vector<std::string_view> SplitTabs(std::string_view s) {
  std::vector<std::string_view> out;
  size_t b = 0;
  for (;;) {
    const size_t tab = s.find('\t', b);
    if (tab == std::string_view::npos) {
      out.push_back(s.substr(b));
      return out;
    }
    out.push_back(s.substr(b, tab - b));
    b = tab + 1;
  }
}

bool IsAsciiAlpha(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// "CLASSES :" / "CLASSES:" / "CODE :\tFORM-A": the keyword, optional blanks,
// a colon. `rest` receives what follows the colon.
bool IsSection(std::string_view line,
               std::string_view keyword,
               std::string_view* rest = nullptr) {
  const std::string_view t = Trim(line);
  if (t.substr(0, keyword.size()) != keyword) return false;
  size_t i = keyword.size();
  while (i < t.size() && IsBlank(t[i])) ++i;
  if (i >= t.size() || t[i] != ':') return false;
  if (rest) *rest = t.substr(i + 1);
  return true;
}

const char* const kSections[] = {"CODE", "CLASSES", "DESCRIPTION", "FEATURES",
                                 "MTG"};

// Index in kSections of the section this line opens, -1 if none.
int SectionOf(std::string_view line) {
  for (int i = 0; i < 5; ++i) {
    if (IsSection(line, kSections[i])) return i;
  }
  return -1;
}

bool KnownFeatureType(std::string_view type) {
  static const char* const kTypes[] = {
      "INT",      "REAL",       "STRING", "ALPHA",      "DD/MM",
      "DD/MM/YY", "DD/MM/YYYY", "MM/YY",  "DD/MM-TIME", "DD/MM/YY-TIME",
      "GEOMETRY", "APPEARANCE", "OBJECT"};
  for (const char* t : kTypes) {
    if (type == t) return true;
  }
  return false;
}

// A relation between two labels in the code.
enum class Op { kDecompose, kSuccessor, kBranch, kRange, kBranchRange };

struct Token {
  Op op = Op::kDecompose;
  bool features_on_all = false;  // '<.<' and '+.+'
  std::string_view symbol;
  std::string_view label;
  int index = -1;
};

class Parser {
 public:
  Parser(const std::string& text, const std::string& source, MtgDocument* doc)
      : lines_(text), source_(source), doc_(doc) {}

  Status Run();

 private:
  Status Error(int line, const std::string& message) const {
    return Status::InvalidInput(FileLineMessage(source_, line, message));
  }

  // Next line that is neither blank nor a comment; false at the end.
  bool NextLine(std::string_view* line);
  Status ParseHeader();
  Status ParseColumnHeader(std::string_view line);
  Status ParseCodeLine(std::string_view line);
  Status Tokenize(std::string_view code, std::vector<Token>* tokens);
  Status AddVertex(const Token& token,
                   int complex,
                   int parent,
                   MtgEdge edge,
                   std::string label,
                   int index,
                   int* id);
  Status ApplyToken(const Token& token,
                    int* cur,
                    std::vector<int>* feature_targets);
  Status CheckFeatureValue(const MtgFeature& feature, std::string_view value);

  text::LineScanner lines_;  // skips a byte-order mark, drops CR
  const std::string& source_;
  MtgDocument* doc_;

  int line_number_ = 0;

  // Code section state.
  int first_feature_column_ = 1 << 30;  // number of topology columns
  std::vector<int> feature_of_column_;  // feature index by TAB cell, -1 none
  std::vector<int> last_in_column_;     // last entity written in each column
  std::vector<std::pair<int, MtgEdge>> pending_;  // per vertex, see ApplyToken
  std::map<std::string, int> aliases_;
  int alias_feature_ = -1;
  int last_entity_ = -1;  // last entity of the previous code line
};

bool Parser::NextLine(std::string_view* line) {
  std::string_view l;
  while (lines_.Next(&l)) {
    line_number_ = lines_.line_number();
    const std::string_view t = Trim(l);
    if (t.empty()) continue;
    if (t[0] == '#') {
      doc_->comments.emplace_back(line_number_, std::string(t.substr(1)));
      continue;
    }
    *line = l;
    return true;
  }
  return false;
}

Status Parser::Run() {
  *doc_ = MtgDocument();
  doc_->source_name = source_;
  Status status = ParseHeader();
  if (!status.ok()) return status;
  std::string_view line;
  if (!NextLine(&line)) {
    return Error(line_number_ + 1,
                 "missing the ENTITY-CODE (or TOPO) line after MTG:");
  }
  status = ParseColumnHeader(line);
  if (!status.ok()) return status;
  while (NextLine(&line)) {
    status = ParseCodeLine(line);
    if (!status.ok()) return status;
  }
  if (doc_->vertices.empty()) {
    return Error(line_number_, "the MTG: section has no entity");
  }
  return Status::Ok();
}

Status Parser::ParseHeader() {
  std::string_view line;
  // CODE:
  if (!NextLine(&line) || !IsSection(StripComment(line), "CODE")) {
    return Error(std::max(line_number_, 1),
                 "expected the 'CODE:' section (CODE: FORM-A) first");
  }
  {
    std::string_view rest;
    IsSection(StripComment(line), "CODE", &rest);
    const auto tokens = Tokens(rest);
    if (tokens.size() != 1 ||
        (tokens[0] != "FORM-A" && tokens[0] != "FORM-B")) {
      return Error(line_number_, "CODE: must be FORM-A or FORM-B, found " +
                                     Quote(Trim(rest)));
    }
    doc_->code = std::string(tokens[0]);
  }
  // The four sections after CODE, in order; each ends at the next keyword.
  int section = 1;
  if (!NextLine(&line) || SectionOf(StripComment(line)) != 1) {
    return Error(line_number_, "expected the 'CLASSES:' section after CODE:");
  }
  bool need_table_header = true;
  while (NextLine(&line)) {
    const std::string_view content = StripComment(line);
    const int next = SectionOf(content);
    if (next >= 0) {
      // DESCRIPTION and FEATURES may be empty (no header line either).
      if (need_table_header && section == 1) {
        return Error(line_number_, std::string("the '") + kSections[section] +
                                       ":' section has no column header");
      }
      if (next != section + 1) {
        return Error(line_number_,
                     std::string("missing '") + kSections[section + 1] +
                         ":' section (found '" + kSections[next] + ":')");
      }
      section = next;
      need_table_header = true;
      if (section == 4) return Status::Ok();
      continue;
    }
    const auto tokens = Tokens(content);
    if (tokens.empty()) continue;  // a line that was only a comment
    if (need_table_header) {
      static const std::vector<std::vector<std::string_view>> kHeaders = {
          {},
          {"SYMBOL", "SCALE", "DECOMPOSITION", "INDEXATION", "DEFINITION"},
          {"LEFT", "RIGHT", "RELTYPE", "MAX"},
          {"NAME", "TYPE"}};
      if (tokens != kHeaders[section]) {
        std::string expected;
        for (std::string_view h : kHeaders[section]) {
          expected += (expected.empty() ? "" : " ") + std::string(h);
        }
        return Error(line_number_, std::string("the '") + kSections[section] +
                                       ":' column header must be '" + expected +
                                       "'");
      }
      need_table_header = false;
      continue;
    }
    if (section == 1) {
      if (tokens.size() != 5) {
        return Error(line_number_,
                     "a class needs 5 fields (SYMBOL SCALE DECOMPOSITION "
                     "INDEXATION DEFINITION), found " +
                         std::to_string(tokens.size()));
      }
      MtgClass c;
      c.symbol = std::string(tokens[0]);
      c.line = line_number_;
      bool alpha = !c.symbol.empty();
      for (char ch : c.symbol) alpha = alpha && IsAsciiAlpha(ch);
      if (c.symbol != "$" && !alpha) {
        return Error(line_number_, "bad class symbol " + Quote(tokens[0]) +
                                       " (letters only)");
      }
      int64_t scale = -1;
      if (!ParseInt64(tokens[1], &scale) || scale < 0 || scale > 1000 ||
          !IsDigit(tokens[1][0])) {
        return Error(line_number_,
                     "bad scale " + Quote(tokens[1]) + " of class " + c.symbol);
      }
      c.scale = static_cast<int>(scale);
      if ((c.symbol == "$") != (c.scale == 0)) {
        return Error(line_number_, "class " + c.symbol + " has scale " +
                                       std::to_string(c.scale) +
                                       " (only '$' has scale 0)");
      }
      if (doc_->FindClass(c.symbol)) {
        return Error(line_number_, "class " + c.symbol + " declared twice");
      }
      c.decomposition = std::string(tokens[2]);
      c.indexation = std::string(tokens[3]);
      c.definition = std::string(tokens[4]);
      doc_->classes.push_back(std::move(c));
    } else if (section == 2) {
      if (tokens.size() < 4) {
        return Error(line_number_,
                     "a description row needs LEFT RIGHT RELTYPE MAX");
      }
      MtgDescriptionRow row;
      row.line = line_number_;
      row.left = std::string(tokens[0]);
      const std::string_view rel = tokens[tokens.size() - 2];
      if (rel != "<" && rel != "+") {
        return Error(line_number_,
                     "RELTYPE must be '<' or '+', found " + Quote(rel));
      }
      row.relation = rel[0];
      row.max = std::string(tokens.back());
      int64_t max_value = 0;
      if (row.max != "?" && !ParseInt64(row.max, &max_value)) {
        return Error(line_number_,
                     "MAX must be '?' or an integer, found " + Quote(row.max));
      }
      std::string right;
      for (size_t i = 1; i + 2 < tokens.size(); ++i) right += tokens[i];
      size_t b = 0;
      while (b <= right.size()) {
        size_t comma = right.find(',', b);
        if (comma == std::string::npos) comma = right.size();
        if (comma > b) row.right.push_back(right.substr(b, comma - b));
        b = comma + 1;
      }
      doc_->description.push_back(std::move(row));
    } else {
      if (tokens.size() != 2 && tokens.size() != 3) {
        return Error(line_number_, "a feature needs NAME TYPE");
      }
      MtgFeature f;
      f.name = std::string(tokens[0]);
      f.type = std::string(tokens[1]);
      f.line = line_number_;
      if (tokens.size() == 3) f.argument = std::string(tokens[2]);
      if (!KnownFeatureType(f.type)) {
        return Error(line_number_,
                     "unknown type " + Quote(f.type) + " of feature " + f.name);
      }
      if (tokens.size() == 3 && f.type != "GEOMETRY" &&
          f.type != "APPEARANCE") {
        return Error(line_number_, "feature " + f.name + ": unexpected text " +
                                       Quote(tokens[2]));
      }
      if (doc_->FindFeature(f.name)) {
        return Error(line_number_, "feature " + f.name + " declared twice");
      }
      doc_->features.push_back(std::move(f));
    }
  }
  return Error(line_number_ + 1, std::string("missing '") +
                                     kSections[std::min(section + 1, 4)] +
                                     ":' section");
}

Status Parser::ParseColumnHeader(std::string_view line) {
  const std::vector<std::string_view> cells = SplitTabs(line);
  const auto first = Tokens(StripComment(cells[0]));
  if (first.size() != 1 || (first[0] != "ENTITY-CODE" && first[0] != "TOPO")) {
    return Error(line_number_,
                 "the line after MTG: must start with ENTITY-CODE or TOPO "
                 "followed by TAB-separated feature names");
  }
  for (int c = 1; c < static_cast<int>(cells.size()); ++c) {
    const auto tokens = Tokens(StripComment(cells[c]));
    if (tokens.empty()) continue;
    if (tokens.size() > 1) {
      return Error(line_number_, "feature names must be separated by TABs: " +
                                     Quote(Trim(cells[c])));
    }
    const std::string name(tokens[0]);
    int f = -1;
    for (int i = 0; i < static_cast<int>(doc_->features.size()); ++i) {
      if (doc_->features[i].name == name) f = i;
    }
    if (f < 0) {
      return Error(line_number_, "column " + std::to_string(c + 1) +
                                     ": feature " + Quote(name) +
                                     " is not declared in FEATURES:");
    }
    if (doc_->features[f].column >= 0) {
      return Error(line_number_, "feature " + name + " appears twice");
    }
    doc_->features[f].column = c;
    if (static_cast<int>(feature_of_column_.size()) <= c) {
      feature_of_column_.resize(c + 1, -1);
    }
    feature_of_column_[c] = f;
    first_feature_column_ = std::min(first_feature_column_, c);
    if (name == "Alias") alias_feature_ = f;
  }
  return Status::Ok();
}

Status Parser::Tokenize(std::string_view code, std::vector<Token>* tokens) {
  size_t i = 0;
  while (i < code.size()) {
    Token t;
    const std::string_view rest = code.substr(i);
    if (rest.substr(0, 3) == "<.<") {
      t.op = Op::kRange;
      t.features_on_all = true;
      i += 3;
    } else if (rest.substr(0, 3) == "+.+") {
      t.op = Op::kBranchRange;
      t.features_on_all = true;
      i += 3;
    } else if (rest.substr(0, 2) == "<<") {
      t.op = Op::kRange;
      i += 2;
    } else if (rest.substr(0, 2) == "++") {
      t.op = Op::kBranchRange;
      i += 2;
    } else if (rest[0] == '<') {
      t.op = Op::kSuccessor;
      ++i;
    } else if (rest[0] == '+') {
      t.op = Op::kBranch;
      ++i;
    } else if (rest[0] == '/') {
      t.op = Op::kDecompose;
      ++i;
    } else {
      return Error(line_number_, "expected '/', '<', '+', '<<' or '++' at " +
                                     Quote(rest) + " in " + Quote(code));
    }
    const size_t b = i;
    while (i < code.size() && IsAsciiAlpha(code[i])) ++i;
    const size_t d = i;
    while (i < code.size() && IsDigit(code[i])) ++i;
    if (d == b) {
      return Error(line_number_, "expected a class symbol after " +
                                     Quote(code.substr(b > 0 ? b - 1 : 0, 1)) +
                                     " in " + Quote(code));
    }
    t.symbol = code.substr(b, d - b);
    t.label = code.substr(b, i - b);
    if (i > d) {
      if (i - d > static_cast<size_t>(kMaxIndexDigits)) {
        return Error(line_number_, "index too large in " + Quote(t.label));
      }
      int64_t index = 0;
      ParseInt64(code.substr(d, i - d), &index);
      t.index = static_cast<int>(index);
    }
    tokens->push_back(t);
  }
  return Status::Ok();
}

Status Parser::AddVertex(const Token& token,
                         int complex,
                         int parent,
                         MtgEdge edge,
                         std::string label,
                         int index,
                         int* id) {
  if (doc_->vertices.size() >= kMaxVertices) {
    return Error(line_number_,
                 "more than " + std::to_string(kMaxVertices) + " entities");
  }
  MtgVertex v;
  v.symbol = std::string(token.symbol);
  v.index = index;
  v.label = std::move(label);
  v.scale = doc_->FindClass(v.symbol)->scale;
  v.complex = complex;
  v.parent = parent;
  v.edge = parent >= 0 ? edge : MtgEdge::kNone;
  v.line = line_number_;
  *id = static_cast<int>(doc_->vertices.size());
  doc_->vertices.push_back(std::move(v));
  pending_.emplace_back(-1, MtgEdge::kNone);
  return Status::Ok();
}

// Applies one relation + label to the current entity `*cur` (-1: the whole
// database '$') and moves *cur to the new entity.
Status Parser::ApplyToken(const Token& token,
                          int* cur,
                          std::vector<int>* feature_targets) {
  const MtgClass* klass = doc_->FindClass(std::string(token.symbol));
  if (!klass || klass->scale == 0) {
    return Error(line_number_, "unknown class " + Quote(token.symbol) + " in " +
                                   Quote(token.label));
  }
  const int s = klass->scale;
  auto& vertices = doc_->vertices;
  const int cur_scale = *cur < 0 ? 0 : vertices[*cur].scale;
  int id = -1;
  switch (token.op) {
    case Op::kDecompose: {
      // '/X': X is a component of the current entity. From a finer or equal
      // scale, climb to the complex of scale s-1 (OpenAlea's "/P/P" case).
      int complex = -1;
      if (cur_scale == s - 1) {
        complex = *cur;
      } else if (cur_scale >= s) {
        complex = s == 1 ? -1 : doc_->ComplexAtScale(*cur, s - 1);
      } else {
        return Error(line_number_,
                     "'/" + std::string(token.label) + "' (scale " +
                         std::to_string(s) + ") cannot decompose " +
                         (*cur < 0 ? std::string("the database '$'")
                                   : "'" + vertices[*cur].label + "'") +
                         " (scale " + std::to_string(cur_scale) + ")");
      }
      // The first component of an entity created by a cross-scale edge
      // ("E35+D94/E1") takes the edge at its own scale: E1's parent is E35.
      int parent = -1;
      MtgEdge edge = MtgEdge::kNone;
      std::pair<int, MtgEdge> pending(-1, MtgEdge::kNone);
      if (complex >= 0 && pending_[complex].first >= 0) {
        const int source = pending_[complex].first;
        edge = pending_[complex].second;
        pending_[complex].first = -1;
        if (vertices[source].scale >= s) {
          parent = doc_->ComplexAtScale(source, s);
          if (vertices[source].scale > s) pending = {source, edge};
        }
      }
      Status st = AddVertex(token, complex, parent, edge,
                            std::string(token.label), token.index, &id);
      if (!st.ok()) return st;
      pending_[id] = pending;
      break;
    }
    case Op::kSuccessor:
    case Op::kBranch: {
      const MtgEdge edge =
          token.op == Op::kSuccessor ? MtgEdge::kSuccessor : MtgEdge::kBranch;
      if (*cur < 0) {
        return Error(line_number_, "'" + std::string(ToString(edge)) +
                                       std::string(token.label) +
                                       "' has no entity before it");
      }
      if (cur_scale < s) {
        return Error(line_number_,
                     "'" + std::string(ToString(edge)) +
                         std::string(token.label) + "' (scale " +
                         std::to_string(s) + ") cannot follow '" +
                         vertices[*cur].label + "' of the coarser scale " +
                         std::to_string(cur_scale) + " (use '/')");
      }
      // Same scale: a plain edge. From a finer scale ("E35+D94"): the edge is
      // derived between E35's complex at scale s and X, and kept pending for
      // X's first component at the finer scale.
      const int parent = doc_->ComplexAtScale(*cur, s);
      if (parent < 0) return Error(line_number_, "internal: no complex");
      Status st = AddVertex(token, vertices[parent].complex, parent, edge,
                            std::string(token.label), token.index, &id);
      if (!st.ok()) return st;
      if (cur_scale > s) pending_[id] = {*cur, edge};
      break;
    }
    case Op::kRange:
    case Op::kBranchRange: {
      const char* op = token.op == Op::kRange
                           ? (token.features_on_all ? "<.<" : "<<")
                           : (token.features_on_all ? "+.+" : "++");
      if (*cur < 0 || vertices[*cur].symbol != token.symbol ||
          vertices[*cur].index < 0 || token.index < 0) {
        return Error(line_number_,
                     std::string("'") + op + std::string(token.label) +
                         "' needs an indexed entity of class " +
                         std::string(token.symbol) + " before it" +
                         (*cur >= 0 ? " (found '" + vertices[*cur].label + "')"
                                    : std::string()));
      }
      const int64_t from = vertices[*cur].index;
      const int64_t count = static_cast<int64_t>(token.index) - from;
      if (count <= 0) {
        return Error(line_number_, std::string("empty range '") +
                                       vertices[*cur].label + op +
                                       std::string(token.label) + "'");
      }
      if (count > kMaxRangeLength) {
        return Error(line_number_,
                     std::string("range '") + vertices[*cur].label + op +
                         std::string(token.label) + "' is too long");
      }
      const MtgEdge edge =
          token.op == Op::kRange ? MtgEdge::kSuccessor : MtgEdge::kBranch;
      feature_targets->clear();
      int prev = *cur;
      for (int64_t i = from + 1; i <= token.index; ++i) {
        Status st = AddVertex(token, vertices[prev].complex, prev, edge,
                              std::string(token.symbol) + std::to_string(i),
                              static_cast<int>(i), &id);
        if (!st.ok()) return st;
        if (token.features_on_all) feature_targets->push_back(id);
        prev = id;
      }
      break;
    }
  }
  *cur = id;
  if (!token.features_on_all) feature_targets->assign(1, id);
  return Status::Ok();
}

Status Parser::CheckFeatureValue(const MtgFeature& feature,
                                 std::string_view value) {
  if (feature.type == "INT") {
    int64_t v = 0;
    if (!ParseInt64(value, &v)) {
      return Error(line_number_, "feature " + feature.name +
                                     " (INT): bad value " + Quote(value));
    }
  } else if (feature.type == "REAL") {
    double v = 0;
    if (!ParseFiniteDouble(value, &v)) {
      return Error(line_number_, "feature " + feature.name +
                                     " (REAL): bad value " + Quote(value));
    }
  }
  return Status::Ok();
}

Status Parser::ParseCodeLine(std::string_view line) {
  const std::vector<std::string_view> cells = SplitTabs(line);
  // The column of a code is its leading TAB count.
  int k = 0;
  const int n_cells = static_cast<int>(cells.size());
  while (k < n_cells && Trim(cells[k]).empty()) ++k;
  if (k >= n_cells) return Status::Ok();
  if (k >= first_feature_column_) {
    return Error(line_number_,
                 "no entity code in the " +
                     std::to_string(first_feature_column_) +
                     " topology columns (the line starts in column " +
                     std::to_string(k + 1) + ", a feature column)");
  }
  const std::string_view topo = Trim(StripComment(cells[k]));
  if (topo.empty()) return Status::Ok();  // a '#' comment cell
  const auto words = Tokens(topo);
  if (words.size() != 1) {
    return Error(line_number_,
                 "unexpected text after the code " + Quote(words[0]));
  }
  const int last_topo = std::min(first_feature_column_, n_cells);
  for (int c = k + 1; c < last_topo; ++c) {
    if (!Trim(StripComment(cells[c])).empty()) {
      return Error(line_number_, "unexpected text " + Quote(Trim(cells[c])) +
                                     " in topology column " +
                                     std::to_string(c + 1) +
                                     " (one code per line)");
    }
  }
  std::vector<std::pair<int, std::string_view>> values;
  for (int c = std::max(last_topo, k + 1); c < n_cells; ++c) {
    const std::string_view v = Trim(StripComment(cells[c]));
    if (v.empty()) continue;
    const int f = c < static_cast<int>(feature_of_column_.size())
                      ? feature_of_column_[c]
                      : -1;
    if (f < 0) {
      return Error(line_number_, "value " + Quote(v) + " in column " +
                                     std::to_string(c + 1) +
                                     " has no feature name in the header");
    }
    Status st = CheckFeatureValue(doc_->features[f], v);
    if (!st.ok()) return st;
    values.emplace_back(f, v);
  }
  auto to_map = [&]() {
    std::map<std::string, std::string> m;
    for (const auto& fv : values) {
      m[doc_->features[fv.first].name] = std::string(fv.second);
    }
    return m;
  };

  std::string_view code = topo;
  if (code == "*") {
    // A dated observation of the previous line's entity.
    if (last_entity_ < 0) {
      return Error(line_number_, "'*' line with no entity before it");
    }
    doc_->vertices[last_entity_].observations.push_back(to_map());
    return Status::Ok();
  }
  int cur = -1;
  if (code[0] == '^') {
    // '^' continues the latest code written in the same column.
    code.remove_prefix(1);
    if (k >= static_cast<int>(last_in_column_.size()) ||
        last_in_column_[k] < 0) {
      return Error(line_number_,
                   "'^' in column " + std::to_string(k + 1) +
                       " but no code was written in that column before");
    }
    cur = last_in_column_[k];
  } else if (k > 0) {
    // Otherwise a code continues the latest code of the column to its left.
    if (k - 1 >= static_cast<int>(last_in_column_.size()) ||
        last_in_column_[k - 1] < 0) {
      return Error(line_number_, "code in column " + std::to_string(k + 1) +
                                     " but no code in column " +
                                     std::to_string(k) + " to continue");
    }
    cur = last_in_column_[k - 1];
  }
  if (!code.empty() && code[0] == '(') {
    const size_t close = code.find(')');
    if (close == std::string_view::npos) {
      return Error(line_number_, "unclosed alias in " + Quote(topo));
    }
    const std::string alias(Trim(code.substr(1, close - 1)));
    const auto it = aliases_.find(alias);
    if (it == aliases_.end()) {
      return Error(line_number_, "unknown alias " + Quote(alias));
    }
    cur = it->second;
    code.remove_prefix(close + 1);
  }
  if (code.empty()) {
    return Error(line_number_, "no entity in " + Quote(topo));
  }
  std::vector<Token> tokens;
  Status st = Tokenize(code, &tokens);
  if (!st.ok()) return st;
  std::vector<int> targets;
  for (const Token& t : tokens) {
    st = ApplyToken(t, &cur, &targets);
    if (!st.ok()) return st;
  }
  // The line's features belong to its last entity (to every entity of a
  // '<.<' or '+.+' range).
  if (!values.empty()) {
    const auto m = to_map();
    for (int v : targets) {
      for (const auto& kv : m) doc_->vertices[v].features[kv.first] = kv.second;
    }
  }
  if (alias_feature_ >= 0) {
    for (const auto& fv : values) {
      if (fv.first == alias_feature_) aliases_[std::string(fv.second)] = cur;
    }
  }
  // Columns to the right are closed: a later '^' there would be ambiguous.
  last_in_column_.resize(k + 1, -1);
  last_in_column_[k] = cur;
  last_entity_ = cur;
  return Status::Ok();
}

}  // namespace

Status ParseMtg(const std::string& text,
                const std::string& source_name,
                MtgDocument* document) {
  Parser parser(text, source_name, document);
  return parser.Run();
}

Status ReadMtg(const std::string& path, MtgDocument* document) {
  std::string text;
  Status status = ReadFileToString(path, &text);
  if (!status.ok()) return status;
  return ParseMtg(text, path, document);
}

}  // namespace plantkit
