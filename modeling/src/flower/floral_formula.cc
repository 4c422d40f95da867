#include "plantkit/modeling/flower/floral_formula.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace plantkit {
namespace flower {
namespace {

constexpr size_t kMaxFormulaBytes = 4096;
constexpr int kMaxCount = 100000;
constexpr char32_t kInfinity = 0x221E;

// Code points of the formula; invalid UTF-8 is reported at its column.
bool DecodeUtf8(const std::string& text,
                std::vector<char32_t>* out,
                int* bad_column) {
  size_t i = 0;
  while (i < text.size()) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    int extra;
    char32_t cp;
    if (c < 0x80) {
      cp = c, extra = 0;
    } else if ((c & 0xE0) == 0xC0) {
      cp = c & 0x1F, extra = 1;
    } else if ((c & 0xF0) == 0xE0) {
      cp = c & 0x0F, extra = 2;
    } else if ((c & 0xF8) == 0xF0) {
      cp = c & 0x07, extra = 3;
    } else {
      *bad_column = static_cast<int>(out->size()) + 1;
      return false;
    }
    for (int k = 1; k <= extra; ++k) {
      if (i + k >= text.size()) {
        *bad_column = static_cast<int>(out->size()) + 1;
        return false;
      }
      const unsigned char cc = static_cast<unsigned char>(text[i + k]);
      if ((cc & 0xC0) != 0x80) {
        *bad_column = static_cast<int>(out->size()) + 1;
        return false;
      }
      cp = (cp << 6) | (cc & 0x3F);
    }
    if ((extra == 1 && cp < 0x80) || (extra == 2 && cp < 0x800) ||
        (extra == 3 && (cp < 0x10000 || cp > 0x10FFFF)) ||
        (cp >= 0xD800 && cp <= 0xDFFF)) {
      *bad_column = static_cast<int>(out->size()) + 1;
      return false;
    }
    out->push_back(cp);
    i += extra + 1;
  }
  return true;
}

std::string Describe(char32_t cp) {
  if (cp == 0) return "the end of the formula";
  std::string s;
  if (cp < 0x80) {
    if (cp < 0x20 || cp == 0x7F) {
      std::ostringstream m;
      m << "control character U+" << std::hex << static_cast<unsigned>(cp);
      return m.str();
    }
    s.push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    s.push_back(static_cast<char>(0xC0 | (cp >> 6)));
    s.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    s.push_back(static_cast<char>(0xE0 | (cp >> 12)));
    s.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    s.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    s.push_back(static_cast<char>(0xF0 | (cp >> 18)));
    s.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    s.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    s.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
  return "'" + s + "'";
}

bool IsSpace(char32_t c) {
  return c == ' ' || c == '\t' || c == 0xA0 || c == 0x2009;
}

// One parsed count part: how many, and whether it is indefinite.
struct Count {
  int count = 0;
  int min_count = 0;
  bool indefinite = false;
};

class Parser {
 public:
  explicit Parser(std::vector<char32_t> text) : text_(std::move(text)) {}

  bool Parse(FloralDiagram* out) {
    SkipSpace();
    bool any_term = false;
    while (!AtEnd()) {
      const char32_t c = Peek();
      if (c == '*' || c == 0x2295) {
        diagram_.symmetry = Symmetry::kRadial;
        ++pos_;
      } else if (c == 0x2191 || c == '%') {
        diagram_.symmetry = Symmetry::kBilateral;
        ++pos_;
      } else if (c == 0x26A5 || c == 0x263F || c == 0x2642 || c == 0x2640) {
        ++pos_;
      } else {
        if (!ParseTerm()) return false;
        any_term = true;
      }
      if (!AtEnd() && !IsSpace(Peek())) {
        return Fail("expected a space between terms");
      }
      SkipSpace();
    }
    if (!any_term) return Fail("expected an organ (K, C, P, A, G or Br)");
    if (diagram_.whorls.empty()) {
      return FailAt(1, "every organ count is 0: the flower has no organ");
    }
    *out = diagram_;
    return true;
  }

  const std::string& message() const { return message_; }
  int column() const { return column_; }

 private:
  bool AtEnd() const { return pos_ >= text_.size(); }
  char32_t Peek(size_t ahead = 0) const {
    return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : 0;
  }
  void SkipSpace() {
    while (!AtEnd() && IsSpace(Peek())) ++pos_;
  }
  bool Fail(const std::string& what) {
    return FailAt(static_cast<int>(pos_) + 1, what);
  }
  bool FailAt(int column, const std::string& what) {
    column_ = column;
    const char32_t found =
        static_cast<size_t>(column - 1) < text_.size() ? text_[column - 1] : 0;
    message_ = "column " + std::to_string(column) + ": " + what + ", found " +
               Describe(found);
    return false;
  }

  // term := '[' chain { chain } ']' | chain
  bool ParseTerm() {
    if (Peek() != '[') return ParseChain(nullptr);
    ++pos_;
    SkipSpace();
    std::vector<int> first;
    bool have_first = false;
    int chains = 0;
    while (true) {
      if (AtEnd()) return Fail("expected ']' to close the adnation group");
      if (Peek() == ']') break;
      if (Peek() == '[') return Fail("adnation groups do not nest");
      std::vector<int> whorls;
      if (!ParseChain(&whorls)) return false;
      ++chains;
      if (!have_first) {
        first = whorls;
        have_first = !first.empty();
      } else {
        for (size_t i = 0; i < whorls.size(); ++i) {
          Whorl& w = diagram_.whorls[whorls[i]];
          if (w.adnate_to != -1)
            continue;  // a '_' inside the chain already says
          w.adnate_to = first[std::min(i, first.size() - 1)];
        }
      }
      if (Peek() == ']') break;
      if (!IsSpace(Peek())) return Fail("expected a space or ']'");
      SkipSpace();
    }
    if (chains < 2)
      return Fail("an adnation group '[ ]' needs at least two organs");
    ++pos_;  // ']'
    return CheckAdnation();
  }

  // chain := organ { '_' organ }
  bool ParseChain(std::vector<int>* chain_whorls) {
    std::vector<int> previous;
    if (!ParseOrgan(&previous)) return false;
    if (chain_whorls)
      chain_whorls->insert(chain_whorls->end(), previous.begin(),
                           previous.end());
    while (Peek() == '_' && pos_ > 0 && !IsSpace(text_[pos_ - 1])) {
      ++pos_;
      std::vector<int> next;
      if (!ParseOrgan(&next)) return false;
      if (!previous.empty()) {
        for (size_t i = 0; i < next.size(); ++i) {
          diagram_.whorls[next[i]].adnate_to =
              previous[std::min(i, previous.size() - 1)];
        }
      }
      if (!CheckAdnation()) return false;
      if (chain_whorls)
        chain_whorls->insert(chain_whorls->end(), next.begin(), next.end());
      previous = next;
    }
    return true;
  }

  bool CheckAdnation() {
    for (size_t i = 0; i < diagram_.whorls.size(); ++i) {
      const Whorl& w = diagram_.whorls[i];
      if (w.adnate_to < 0) continue;
      const Whorl& host = diagram_.whorls[w.adnate_to];
      if (static_cast<int>(host.kind) <= static_cast<int>(w.kind)) {
        return FailAt(organ_column_[i],
                      std::string("a ") + ToString(w.kind) +
                          " whorl cannot be fused onto the " +
                          ToString(host.kind) +
                          " whorl inside it (write the outer organ first)");
      }
      if (host.layout == WhorlLayout::kIndefinite) {
        return FailAt(organ_column_[i],
                      "organs cannot be fused onto an indefinite (∞) whorl");
      }
    }
    return true;
  }

  // organ := [ovary] letter [mark] counts
  bool ParseOrgan(std::vector<int>* whorls) {
    const int column = static_cast<int>(pos_) + 1;
    bool has_ovary = false;
    OvaryPosition ovary = OvaryPosition::kSuperior;
    if (Peek() == '_' || Peek() == '-' || Peek() == '^') {
      has_ovary = true;
      ovary = Peek() == '_'   ? OvaryPosition::kSuperior
              : Peek() == '-' ? OvaryPosition::kHalfInferior
                              : OvaryPosition::kInferior;
      ++pos_;
      if (Peek() != 'G' && Peek() != 0x1E20) {
        return Fail("an ovary mark ('_', '-' or '^') must be followed by G");
      }
    }
    OrganKind kind;
    bool tepal = false;
    const char32_t c = Peek();
    if (c == 'K') {
      kind = OrganKind::kSepal;
    } else if (c == 'C') {
      kind = OrganKind::kPetal;
    } else if (c == 'P') {
      kind = OrganKind::kPetal;
      tepal = true;
    } else if (c == 'A') {
      kind = OrganKind::kStamen;
    } else if (c == 'G' || c == 0x1E20) {
      kind = OrganKind::kPistil;
      if (c == 0x1E20) {
        if (has_ovary) return Fail("the ovary position is given twice");
        has_ovary = true;
        ovary = OvaryPosition::kInferior;
      }
    } else if (c == 'B' && Peek(1) == 'r') {
      kind = OrganKind::kBract;
      ++pos_;
    } else {
      return Fail("expected an organ letter (K, C, P, A, G or Br)");
    }
    ++pos_;
    const char32_t mark = Peek();
    if (mark == 0x0332 || mark == 0x0331 || mark == 0x0304 || mark == 0x0305) {
      if (kind != OrganKind::kPistil) {
        return Fail(
            "a line above or below marks the ovary and belongs on G only");
      }
      if (has_ovary) return Fail("the ovary position is given twice");
      has_ovary = true;
      ovary = (mark == 0x0332 || mark == 0x0331) ? OvaryPosition::kSuperior
                                                 : OvaryPosition::kInferior;
      ++pos_;
    }
    if (kind == OrganKind::kPistil) {
      if (seen_gynoecium_ && has_ovary && ovary != diagram_.ovary) {
        return FailAt(column,
                      "a second G contradicts the ovary position of the first");
      }
      if (has_ovary) diagram_.ovary = ovary;
      seen_gynoecium_ = true;
    }
    // counts := part { '+' part }
    const size_t counts_start = pos_;
    int parts = 0;
    while (true) {
      bool connate = false;
      std::vector<Count> counts;
      std::vector<int> columns;
      if (Peek() == '(') {
        connate = true;
        ++pos_;
        while (true) {
          columns.push_back(static_cast<int>(pos_) + 1);
          Count n;
          if (!ParseSimple(&n)) return false;
          counts.push_back(n);
          if (Peek() == '+') {
            ++pos_;
            continue;
          }
          if (Peek() == ')') {
            ++pos_;
            break;
          }
          if (Peek() == '(') return Fail("parentheses do not nest");
          return Fail("expected '+' or ')' in a fused count");
        }
      } else {
        if (pos_ == counts_start && !IsDigit(Peek()) && Peek() != kInfinity) {
          return Fail(std::string(
              "expected a count after the organ letter (a number, '∞' "
              "or '(' for fused organs)"));
        }
        columns.push_back(static_cast<int>(pos_) + 1);
        Count n;
        if (!ParseSimple(&n)) return false;
        counts.push_back(n);
      }
      for (size_t i = 0; i < counts.size(); ++i) {
        const Count& n = counts[i];
        if (!n.indefinite && n.count == 0) continue;  // absent organ
        if (diagram_.whorls.size() >= 1000)
          return FailAt(columns[i], "more than 1000 whorls");
        Whorl w;
        w.kind = kind;
        w.tepal = tepal;
        w.connate = connate;
        if (n.indefinite) {
          w.layout = WhorlLayout::kIndefinite;
          w.count = n.count;
          w.min_count = n.min_count;
          w.organ_radius = kind == OrganKind::kPistil ? 0.035 : 0.03;
        } else {
          w.layout = WhorlLayout::kUniform;
          w.count = n.count;
        }
        if (kind == OrganKind::kPistil && connate && n.indefinite) {
          return FailAt(columns[i],
                        "a fused gynoecium needs a definite carpel count");
        }
        whorls->push_back(static_cast<int>(diagram_.whorls.size()));
        organ_column_.push_back(column);
        diagram_.whorls.push_back(w);
      }
      ++parts;
      if (Peek() == '+') {
        ++pos_;
        continue;
      }
      break;
    }
    return true;
  }

  static bool IsDigit(char32_t c) { return c >= '0' && c <= '9'; }

  bool ParseNumber(int* value) {
    if (!IsDigit(Peek())) return Fail("expected a number");
    const size_t start = pos_;
    long long v = 0;
    while (IsDigit(Peek())) {
      v = v * 10 + (Peek() - '0');
      if (v > kMaxCount) {
        pos_ = start;
        return Fail("a count above 100000 (write ∞ for an indefinite number)");
      }
      ++pos_;
    }
    *value = static_cast<int>(v);
    return true;
  }

  // simple := N | '∞' | N '-' N | N '-' '∞'
  bool ParseSimple(Count* out) {
    if (Peek() == kInfinity) {
      ++pos_;
      out->indefinite = true;
      return true;
    }
    int a = 0;
    if (!ParseNumber(&a)) return Fail("expected a count (a number or '∞')");
    if (Peek() != '-') {
      out->count = a;
      return true;
    }
    ++pos_;
    out->indefinite = true;
    out->min_count = a;
    if (Peek() == kInfinity) {
      ++pos_;
      out->count = 0;
      return true;
    }
    const size_t at = pos_;
    int b = 0;
    if (!ParseNumber(&b))
      return Fail("expected the upper bound of a range (a number or '∞')");
    if (b < a || b == 0) {
      pos_ = at;
      return Fail(
          "the upper bound of a range must be at least the lower bound and "
          "above 0");
    }
    out->count = b;
    return true;
  }

  std::vector<char32_t> text_;
  size_t pos_ = 0;
  FloralDiagram diagram_;
  std::vector<int> organ_column_;  // column of the organ letter, per whorl
  bool seen_gynoecium_ = false;
  std::string message_;
  int column_ = 0;
};

}  // namespace

Status ParseFloralFormula(const std::string& formula,
                          FloralDiagram* diagram,
                          FormulaError* error) {
  auto fail = [error](int column, const std::string& message) {
    if (error) error->column = column;
    return Status::InvalidInput(message);
  };
  if (formula.size() > kMaxFormulaBytes) {
    return fail(0, "formula longer than 4096 bytes");
  }
  std::vector<char32_t> text;
  int bad = 0;
  if (!DecodeUtf8(formula, &text, &bad)) {
    return fail(bad, "column " + std::to_string(bad) + ": invalid UTF-8");
  }
  Parser parser(std::move(text));
  FloralDiagram parsed;
  if (!parser.Parse(&parsed)) return fail(parser.column(), parser.message());
  std::string invalid;
  if (!parsed.IsValid(&invalid)) return fail(0, invalid);
  *diagram = parsed;
  if (error) error->column = 0;
  return Status::Ok();
}

std::string FloralFormulaOf(const FloralDiagram& diagram) {
  std::ostringstream out;
  out << (diagram.symmetry == Symmetry::kRadial ? "*" : "\xE2\x86\x91");
  const std::vector<int> order = WhorlsOutsideIn(diagram);
  // Consecutive whorls of the same letter are joined with '+'.
  std::string previous_letter;
  for (size_t k = 0; k < order.size(); ++k) {
    const Whorl& w = diagram.whorls[order[k]];
    std::string letter;
    switch (w.kind) {
      case OrganKind::kBract:
        letter = "Br";
        break;
      case OrganKind::kSepal:
        letter = w.tepal ? "P" : "K";
        break;
      case OrganKind::kPetal:
        letter = w.tepal ? "P" : "C";
        break;
      case OrganKind::kStamen:
        letter = "A";
        break;
      case OrganKind::kPistil:
        letter = "G";
        break;
    }
    std::string count;
    if (w.layout == WhorlLayout::kIndefinite) {
      if (w.min_count > 0) count = std::to_string(w.min_count) + "-";
      count += w.count > 0 && w.min_count > 0 ? std::to_string(w.count)
                                              : "\xE2\x88\x9E";
    } else if (w.layout == WhorlLayout::kFree) {
      count = std::to_string(w.positions.size());
    } else {
      count = std::to_string(w.count);
    }
    if (w.connate) count = "(" + count + ")";
    const bool joined = letter == previous_letter && w.adnate_to < 0;
    if (joined) {
      out << "+" << count;
    } else {
      // '_' right after the previous count: fused onto the organ before it.
      out << (w.adnate_to >= 0 ? "_" : " ");
      if (w.kind == OrganKind::kPistil) {
        out << (diagram.ovary == OvaryPosition::kInferior       ? "^"
                : diagram.ovary == OvaryPosition::kHalfInferior ? "-"
                                                                : "");
      }
      out << letter << count;
    }
    previous_letter = letter;
  }
  return out.str();
}

}  // namespace flower
}  // namespace plantkit
