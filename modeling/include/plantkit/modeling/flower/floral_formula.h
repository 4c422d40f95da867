#ifndef PLANTKIT_MODELING_FLOWER_FLORAL_FORMULA_H_
#define PLANTKIT_MODELING_FLOWER_FLORAL_FORMULA_H_

// The floral formula, as botanists write it, parsed into a FloralDiagram.
// Examples: lily "* P3+3 A3+3 G(3)", buttercup "* K5 C5 A∞ G∞", apple
// "* K5 C5 A∞ Ḡ(5)" (inferior ovary), primrose "* K(5) [C(5) A5] G(5)",
// pea "↑ K(5) C1+2+(2) A(9)+1 G1".
//
// Grammar (UTF-8; whitespace separates terms; columns count code points from
// 1):
//   formula   := { symmetry | sex } term { term }
//   symmetry  := '*' | '⊕'  (actinomorphic)  |  '↑' | '%'  (zygomorphic)
//   sex       := '⚥' | '☿' | '♂' | '♀'       (accepted and ignored)
//   term      := '[' chain { chain } ']'      adnation: the whorls of the later
//                                             chains are fused onto the first
//              | chain
//   chain     := organ { '_' organ }          '_' right after a count: the
//                                             organ after it is fused onto the
//                                             one before it (C(5)_A5)
//   organ     := [ovary] letter [mark] counts
//   letter    := 'K' (sepals) | 'C' (petals) | 'P' (tepals) | 'A' (stamens)
//              | 'G' (carpels) | 'Br' (bracts)
//   ovary     := '_' superior | '-' half-inferior | '^' inferior  (before G
//   only) mark      := U+0332 or U+0331 (line below: superior) | U+0304 or
//   U+0305
//                (line above: inferior); 'Ḡ' (U+1E20) is an inferior G
//   counts    := part { '+' part }            '+' separates whorls, outer first
//   part      := '(' simple { '+' simple } ')'   connate: fused within each
//   whorl
//              | simple
//   simple    := N | '∞' | N '-' N | N '-' '∞'   N: 0..100000; '∞' indefinite
//                                             (area rule), N-M or N-∞ an
//                                             indefinite count between bounds
// A count of 0 (C0) means the organ is absent. A connate gynoecium G(n) is one
// compound pistil of n carpels, at the centre.

#include <string>

#include "plantkit/data_formats/status.h"
#include "plantkit/modeling/flower/floral_diagram.h"

namespace plantkit {
namespace flower {

/// Where parsing stopped, for editors that underline the error.
struct FormulaError {
  int column =
      0;  ///< 1-based code point column of the offending character, 0 if none
};

/// Parses `formula` into *diagram (whorls, symmetry, ovary position; the
/// region radii keep their defaults). On error returns kInvalidInput with a
/// message "column N: what was expected, what was found" and leaves *diagram
/// unchanged; *error (may be null) gets the column.
Status ParseFloralFormula(const std::string& formula,
                          FloralDiagram* diagram,
                          FormulaError* error = nullptr);

/// The formula of a diagram (what `--describe` prints): the inverse of
/// ParseFloralFormula for the diagrams it produces, up to whitespace.
std::string FloralFormulaOf(const FloralDiagram& diagram);

}  // namespace flower
}  // namespace plantkit

#endif  // PLANTKIT_MODELING_FLOWER_FLORAL_FORMULA_H_
