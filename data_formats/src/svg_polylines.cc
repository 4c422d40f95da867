#include "plantkit/data_formats/svg_polylines.h"

#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <utility>

#include "plantkit/data_formats/atomic_file.h"

namespace plantkit {
namespace {

using Affine = Eigen::Matrix<double, 2, 3>;  // [A | t]: x' = A x + t

constexpr double kPi = 3.14159265358979323846;
// Nesting depth of SVG elements we follow; deeper documents are refused so
// the walk (and tinyxml2's own parse) stays bounded.
constexpr int kMaxDepth = 256;
// Segments one curve may be cut into, whatever its tolerance.
constexpr int kMaxSegmentsPerCurve = 4096;

Affine Identity() {
  Affine m;
  m << 1, 0, 0, 0, 1, 0;
  return m;
}

Affine Compose(const Affine& a, const Affine& b) {  // a after b
  Affine m;
  m.leftCols<2>() = a.leftCols<2>() * b.leftCols<2>();
  m.col(2) = a.leftCols<2>() * b.col(2) + a.col(2);
  return m;
}

Eigen::Vector2d Apply(const Affine& m, const Eigen::Vector2d& p) {
  return m.leftCols<2>() * p + m.col(2);
}

std::string Lower(std::string s) {
  for (char& c : s)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// Reads numbers in SVG's compact syntax ("1.5.5-2e3" is 1.5, .5, -2e3).
class NumberScanner {
 public:
  explicit NumberScanner(std::string s) : s_(std::move(s)) {}
  void SkipSeparators() {
    while (
        pos_ < s_.size() &&
        (std::isspace(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == ','))
      ++pos_;
  }
  bool AtEnd() {
    SkipSeparators();
    return pos_ >= s_.size();
  }
  bool PeekIsNumber() {
    SkipSeparators();
    if (pos_ >= s_.size()) return false;
    const char c = s_[pos_];
    return std::isdigit(static_cast<unsigned char>(c)) || c == '-' ||
           c == '+' || c == '.';
  }
  char PeekChar() {
    SkipSeparators();
    return pos_ < s_.size() ? s_[pos_] : '\0';
  }
  char NextChar() { return s_[pos_++]; }
  size_t position() const { return pos_; }
  bool Number(double* v) {
    SkipSeparators();
    const size_t start = pos_;
    size_t p = pos_;
    if (p < s_.size() && (s_[p] == '+' || s_[p] == '-')) ++p;
    bool digits = false;
    while (p < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p])))
      ++p, digits = true;
    if (p < s_.size() && s_[p] == '.') {
      ++p;
      while (p < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p])))
        ++p, digits = true;
    }
    if (!digits) return false;
    if (p < s_.size() && (s_[p] == 'e' || s_[p] == 'E')) {
      size_t q = p + 1;
      if (q < s_.size() && (s_[q] == '+' || s_[q] == '-')) ++q;
      if (q < s_.size() && std::isdigit(static_cast<unsigned char>(s_[q]))) {
        while (q < s_.size() && std::isdigit(static_cast<unsigned char>(s_[q])))
          ++q;
        p = q;
      }
    }
    *v = std::strtod(s_.substr(start, p - start).c_str(), nullptr);
    pos_ = p;
    return std::isfinite(*v);
  }
  // Arc flags may be written without separators ("a1 1 0 01 5 5").
  bool Flag(bool* f) {
    SkipSeparators();
    if (pos_ < s_.size() && (s_[pos_] == '0' || s_[pos_] == '1')) {
      *f = s_[pos_++] == '1';
      return true;
    }
    return false;
  }

 private:
  std::string s_;
  size_t pos_ = 0;
};

bool ParseTransform(const std::string& text, Affine* out, std::string* error) {
  Affine m = Identity();
  size_t pos = 0;
  while (true) {
    while (pos < text.size() &&
           (std::isspace(static_cast<unsigned char>(text[pos])) ||
            text[pos] == ','))
      ++pos;
    if (pos >= text.size()) break;
    const size_t open = text.find('(', pos);
    const size_t close =
        open == std::string::npos ? open : text.find(')', open);
    if (close == std::string::npos) {
      *error = "malformed transform '" + text.substr(0, 80) + "'";
      return false;
    }
    const std::string name = Trim(text.substr(pos, open - pos));
    const std::string args = text.substr(open + 1, close - open - 1);
    NumberScanner scan(args);
    std::vector<double> v;
    double x;
    while (scan.Number(&x)) v.push_back(x);
    if (!scan.AtEnd()) {
      *error =
          "bad number in transform '" + name + "(" + args.substr(0, 60) + ")'";
      return false;
    }
    Affine t = Identity();
    const size_t n = v.size();
    if (name == "matrix" && n == 6) {
      t << v[0], v[2], v[4], v[1], v[3], v[5];
    } else if (name == "translate" && (n == 1 || n == 2)) {
      t(0, 2) = v[0];
      t(1, 2) = n == 2 ? v[1] : 0.0;
    } else if (name == "scale" && (n == 1 || n == 2)) {
      t(0, 0) = v[0];
      t(1, 1) = n == 2 ? v[1] : v[0];
    } else if (name == "rotate" && (n == 1 || n == 3)) {
      const double a = v[0] * kPi / 180.0;
      Affine r = Identity();
      r << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0;
      if (n == 3) {
        Affine to = Identity(), back = Identity();
        to(0, 2) = v[1], to(1, 2) = v[2];
        back(0, 2) = -v[1], back(1, 2) = -v[2];
        r = Compose(to, Compose(r, back));
      }
      t = r;
    } else if (name == "skewX" && n == 1) {
      t(0, 1) = std::tan(v[0] * kPi / 180.0);
    } else if (name == "skewY" && n == 1) {
      t(1, 0) = std::tan(v[0] * kPi / 180.0);
    } else {
      *error = "unsupported transform '" + name + "' with " +
               std::to_string(n) + " values";
      return false;
    }
    m = Compose(m, t);
    pos = close + 1;
  }
  *out = m;
  return true;
}

// Value of a CSS property in a style attribute ("stroke:#fff;stroke-width:2").
std::string StyleValue(const char* style, const std::string& key) {
  if (!style) return "";
  std::stringstream ss(style);
  std::string item;
  while (std::getline(ss, item, ';')) {
    const size_t colon = item.find(':');
    if (colon == std::string::npos) continue;
    if (Trim(item.substr(0, colon)) == key) return Trim(item.substr(colon + 1));
  }
  return "";
}

// A presentation property: style wins over the attribute, as in CSS.
std::string Property(const tinyxml2::XMLElement* e, const std::string& key) {
  std::string v = StyleValue(e->Attribute("style"), key);
  if (!v.empty()) return v;
  const char* a = e->Attribute(key.c_str());
  return a ? Trim(a) : "";
}

struct Inherited {
  Affine transform = Identity();
  std::string stroke;        // colour as written
  std::string stroke_width;  // as written
  // Class attributes of the enclosing elements, innermost first.
  std::vector<std::string> ancestor_classes;
};

// Parses the number with an optional unit suffix of a stroke-width.
double ParseLength(const std::string& text) {
  if (text.empty()) return 0.0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return std::isfinite(v) && v > 0 ? v : 0.0;
}

class SvgPolylineBuilder {
 public:
  SvgPolylineBuilder(const std::string& source,
                     const SvgReadOptions& options,
                     SvgDrawing* drawing)
      : source_(source), options_(options), drawing_(drawing) {}

  Status Walk(const tinyxml2::XMLElement* root) {
    // Iterative depth-first walk in document order (bounded, no recursion).
    struct Frame {
      const tinyxml2::XMLElement* element;
      Inherited inherited;
      int depth;
    };
    std::vector<Frame> stack;
    Inherited base;
    for (const tinyxml2::XMLElement* c = root->LastChildElement(); c;
         c = c->PreviousSiblingElement())
      stack.push_back({c, base, 1});
    while (!stack.empty()) {
      Frame f = stack.back();
      stack.pop_back();
      const tinyxml2::XMLElement* e = f.element;
      if (f.depth > kMaxDepth) {
        return Error(
            e, "elements nested deeper than " + std::to_string(kMaxDepth));
      }
      std::string name = e->Name() ? e->Name() : "";
      const size_t colon = name.find(':');
      if (colon != std::string::npos) name = name.substr(colon + 1);
      static const char* kSkipped[] = {
          "defs",     "clipPath", "mask", "marker", "pattern",   "symbol",
          "metadata", "title",    "desc", "style",  "namedview", "text"};
      if (std::find_if(std::begin(kSkipped), std::end(kSkipped),
                       [&](const char* s) { return name == s; }) !=
          std::end(kSkipped))
        continue;
      if (Property(e, "display") == "none" ||
          Property(e, "visibility") == "hidden")
        continue;
      Inherited here = f.inherited;
      if (const char* t = e->Attribute("transform")) {
        Affine m;
        std::string why;
        if (!ParseTransform(t, &m, &why)) return Error(e, why);
        here.transform = Compose(here.transform, m);
      }
      const std::string stroke = Property(e, "stroke");
      if (!stroke.empty()) here.stroke = stroke;
      const std::string width = Property(e, "stroke-width");
      if (!width.empty()) here.stroke_width = width;
      if (name == "g" || name == "svg" || name == "a" || name == "switch") {
        if (const char* cls = e->Attribute("class"))
          here.ancestor_classes.insert(here.ancestor_classes.begin(), cls);
        for (const tinyxml2::XMLElement* c = e->LastChildElement(); c;
             c = c->PreviousSiblingElement())
          stack.push_back({c, here, f.depth + 1});
        continue;
      }
      Status s;
      if (name == "path") {
        s = Path(e, here);
      } else if (name == "polyline" || name == "polygon") {
        s = Polyline(e, here, name == "polygon");
      } else if (name == "line") {
        s = Line(e, here);
      } else {
        ++drawing_->skipped_shapes;
        Skip(e, "not a line (" + name + ")");
        continue;
      }
      if (!s.ok()) return s;
    }
    return Status::Ok();
  }

 private:
  void Skip(const tinyxml2::XMLElement* e, const std::string& reason) {
    SvgSkippedElement s;
    s.element = e->Name() ? e->Name() : "";
    const char* id = e->Attribute("id");
    s.id = id ? id : "";
    s.line = e->GetLineNum();
    s.reason = reason;
    drawing_->skipped.push_back(std::move(s));
  }

  Status Error(const tinyxml2::XMLElement* e,
               const std::string& message) const {
    std::string what = message;
    if (e) {
      const char* id = e->Attribute("id");
      what = std::string("<") + (e->Name() ? e->Name() : "?") + ">" +
             (id ? std::string(" id '") + id + "'" : std::string()) + ": " +
             message;
    }
    return Status::InvalidInput(
        FileLineMessage(source_, e ? e->GetLineNum() : 0, what));
  }

  Status Emit(const tinyxml2::XMLElement* e,
              const Inherited& in,
              std::vector<Eigen::Vector2d> user_points,
              int subpath) {
    // Drop repeated points (a closing Z onto the start of a one-point path).
    std::vector<Eigen::Vector2d> pts;
    for (const auto& p : user_points)
      if (pts.empty() || (p - pts.back()).norm() > 0) pts.push_back(p);
    if (pts.size() < 2) {  // a dot is not a stroke
      if (!user_points.empty()) Skip(e, "fewer than two distinct points");
      return Status::Ok();
    }
    SvgPolyline s;
    std::string name = e->Name() ? e->Name() : "";
    const size_t colon = name.find(':');
    if (colon != std::string::npos) name = name.substr(colon + 1);
    s.element = name;
    const char* id = e->Attribute("id");
    s.id = id ? id : "";
    s.subpath = subpath;
    s.index = static_cast<int>(drawing_->polylines.size());
    s.line = e->GetLineNum();
    if (const char* cls = e->Attribute("class")) {
      std::stringstream ss(cls);
      std::string token;
      while (ss >> token) s.classes.push_back(token);
    }
    s.ancestor_classes = in.ancestor_classes;
    const Eigen::Matrix2d a = in.transform.leftCols<2>();
    for (auto& p : pts) {
      p = Apply(in.transform, p);
      p.y() = -p.y();  // SVG y points down; returned y points up
    }
    s.points = std::move(pts);
    s.width =
        ParseLength(in.stroke_width) * std::sqrt(std::abs(a.determinant()));
    std::string colour;
    if (NormalizeSvgColour(in.stroke, &colour)) s.stroke_colour = colour;
    total_points_ += static_cast<long long>(s.points.size());
    if (total_points_ > options_.max_points) {
      return Error(e, "more than " + std::to_string(options_.max_points) +
                          " stroke points (raise flatten_tolerance)");
    }
    drawing_->polylines.push_back(std::move(s));
    return Status::Ok();
  }

  int Segments(double deviation_bound) const {
    // Uniform subdivision into n pieces keeps a curve with |B''| <= M within
    // M / (8 n^2) of its chords.
    if (!(deviation_bound > 0)) return 1;
    const double n = std::ceil(
        std::sqrt(deviation_bound / (8.0 * options_.flatten_tolerance)));
    return static_cast<int>(std::clamp(n, 1.0, double(kMaxSegmentsPerCurve)));
  }

  void Cubic(const Eigen::Vector2d& p0,
             const Eigen::Vector2d& p1,
             const Eigen::Vector2d& p2,
             const Eigen::Vector2d& p3,
             std::vector<Eigen::Vector2d>* out) const {
    const double m =
        6.0 * std::max((p0 - 2 * p1 + p2).norm(), (p1 - 2 * p2 + p3).norm());
    const int n = Segments(m);
    for (int i = 1; i <= n; ++i) {
      const double t = double(i) / n, u = 1 - t;
      out->push_back(u * u * u * p0 + 3 * u * u * t * p1 + 3 * u * t * t * p2 +
                     t * t * t * p3);
    }
  }

  void Quadratic(const Eigen::Vector2d& p0,
                 const Eigen::Vector2d& p1,
                 const Eigen::Vector2d& p2,
                 std::vector<Eigen::Vector2d>* out) const {
    const int n = Segments(2.0 * (p0 - 2 * p1 + p2).norm());
    for (int i = 1; i <= n; ++i) {
      const double t = double(i) / n, u = 1 - t;
      out->push_back(u * u * p0 + 2 * u * t * p1 + t * t * p2);
    }
  }

  // SVG 1.1 implementation notes F.6.5: endpoint to centre parameterization.
  void Arc(const Eigen::Vector2d& p0,
           double rx,
           double ry,
           double phi_deg,
           bool large,
           bool sweep,
           const Eigen::Vector2d& p1,
           std::vector<Eigen::Vector2d>* out) const {
    rx = std::abs(rx), ry = std::abs(ry);
    if (rx == 0 || ry == 0 || p0 == p1) {
      out->push_back(p1);
      return;
    }
    const double phi = phi_deg * kPi / 180.0, c = std::cos(phi),
                 s = std::sin(phi);
    const Eigen::Vector2d d = (p0 - p1) / 2;
    const Eigen::Vector2d q(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    const double lambda = q.x() * q.x() / (rx * rx) + q.y() * q.y() / (ry * ry);
    if (lambda > 1) rx *= std::sqrt(lambda), ry *= std::sqrt(lambda);
    const double num =
        rx * rx * ry * ry - rx * rx * q.y() * q.y() - ry * ry * q.x() * q.x();
    const double den = rx * rx * q.y() * q.y() + ry * ry * q.x() * q.x();
    double k = den > 0 ? std::sqrt(std::max(0.0, num / den)) : 0.0;
    if (large == sweep) k = -k;
    const Eigen::Vector2d cq(k * rx * q.y() / ry, -k * ry * q.x() / rx);
    const Eigen::Vector2d centre =
        Eigen::Vector2d(c * cq.x() - s * cq.y(), s * cq.x() + c * cq.y()) +
        (p0 + p1) / 2;
    auto angle = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
      return std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));
    };
    const Eigen::Vector2d u((q.x() - cq.x()) / rx, (q.y() - cq.y()) / ry);
    const Eigen::Vector2d v((-q.x() - cq.x()) / rx, (-q.y() - cq.y()) / ry);
    const double theta1 = angle(Eigen::Vector2d(1, 0), u);
    double dtheta = angle(u, v);
    if (!sweep && dtheta > 0) dtheta -= 2 * kPi;
    if (sweep && dtheta < 0) dtheta += 2 * kPi;
    // Chord sagitta r (1 - cos(h/2)) <= tolerance for a step h.
    const double r = std::max(rx, ry);
    const double h = options_.flatten_tolerance >= r
                         ? kPi / 2
                         : 2 * std::acos(1 - options_.flatten_tolerance / r);
    const int n = static_cast<int>(std::clamp(
        std::ceil(std::abs(dtheta) / h), 1.0, double(kMaxSegmentsPerCurve)));
    for (int i = 1; i <= n; ++i) {
      const double t = theta1 + dtheta * i / n;
      const Eigen::Vector2d e(rx * std::cos(t), ry * std::sin(t));
      out->push_back(centre + Eigen::Vector2d(c * e.x() - s * e.y(),
                                              s * e.x() + c * e.y()));
    }
    out->back() = p1;
  }

  Status Path(const tinyxml2::XMLElement* e, const Inherited& in) {
    const char* d_attr = e->Attribute("d");
    if (!d_attr) {
      Skip(e, "no path data");
      return Status::Ok();
    }
    const std::string d = d_attr;
    NumberScanner scan(d);
    std::vector<Eigen::Vector2d> pts;
    int subpath = 0;
    Eigen::Vector2d cur(0, 0), start(0, 0), last_control(0, 0);
    char last_cmd = 0, cmd = 0;
    auto bad = [&](const std::string& why) {
      return Error(e, "path data at character " +
                          std::to_string(scan.position()) + ": " + why);
    };
    while (!scan.AtEnd()) {
      if (!scan.PeekIsNumber()) {
        cmd = scan.NextChar();
        if (!std::strchr("MmLlHhVvCcSsQqTtAaZz", cmd)) {
          return bad(std::string("unknown command '") + cmd + "'");
        }
      } else if (cmd == 0) {
        return bad("a number before the first command");
      } else if (cmd == 'M') {
        cmd = 'L';  // extra pairs after a moveto are linetos
      } else if (cmd == 'm') {
        cmd = 'l';
      } else if (cmd == 'Z' || cmd == 'z') {
        return bad("a number after closepath");
      }
      const bool rel = std::islower(static_cast<unsigned char>(cmd));
      const char c =
          static_cast<char>(std::toupper(static_cast<unsigned char>(cmd)));
      auto read = [&](int count, double* v) {
        for (int i = 0; i < count; ++i)
          if (!scan.Number(&v[i])) return false;
        return true;
      };
      double v[7];
      const Eigen::Vector2d origin = rel ? cur : Eigen::Vector2d(0, 0);
      if (c == 'M') {
        if (!read(2, v)) return bad("moveto needs x y");
        Status s = Emit(e, in, pts, subpath);
        if (!s.ok()) return s;
        if (pts.size() >= 2) ++subpath;
        cur = origin + Eigen::Vector2d(v[0], v[1]);
        start = cur;
        pts.assign(1, cur);
      } else if (c == 'Z') {
        if (!pts.empty()) pts.push_back(start);
        cur = start;
      } else if (c == 'L' || c == 'T') {
        if (!read(2, v)) return bad(std::string(1, cmd) + " needs x y");
        const Eigen::Vector2d p = origin + Eigen::Vector2d(v[0], v[1]);
        if (c == 'T') {
          const Eigen::Vector2d ctrl = (last_cmd == 'Q' || last_cmd == 'T')
                                           ? 2 * cur - last_control
                                           : cur;
          Quadratic(cur, ctrl, p, &pts);
          last_control = ctrl;
        } else {
          pts.push_back(p);
        }
        cur = p;
      } else if (c == 'H' || c == 'V') {
        if (!read(1, v)) return bad(std::string(1, cmd) + " needs one number");
        if (c == 'H')
          cur.x() = (rel ? cur.x() : 0) + v[0];
        else
          cur.y() = (rel ? cur.y() : 0) + v[0];
        pts.push_back(cur);
      } else if (c == 'C' || c == 'S') {
        Eigen::Vector2d c1, c2, p;
        if (c == 'C') {
          if (!read(6, v)) return bad("curveto needs 6 numbers");
          c1 = origin + Eigen::Vector2d(v[0], v[1]);
          c2 = origin + Eigen::Vector2d(v[2], v[3]);
          p = origin + Eigen::Vector2d(v[4], v[5]);
        } else {
          if (!read(4, v)) return bad("smooth curveto needs 4 numbers");
          c1 = (last_cmd == 'C' || last_cmd == 'S') ? 2 * cur - last_control
                                                    : cur;
          c2 = origin + Eigen::Vector2d(v[0], v[1]);
          p = origin + Eigen::Vector2d(v[2], v[3]);
        }
        if (pts.empty()) pts.push_back(cur);
        Cubic(cur, c1, c2, p, &pts);
        last_control = c2;
        cur = p;
      } else if (c == 'Q') {
        if (!read(4, v)) return bad("quadratic curveto needs 4 numbers");
        const Eigen::Vector2d ctrl = origin + Eigen::Vector2d(v[0], v[1]);
        const Eigen::Vector2d p = origin + Eigen::Vector2d(v[2], v[3]);
        if (pts.empty()) pts.push_back(cur);
        Quadratic(cur, ctrl, p, &pts);
        last_control = ctrl;
        cur = p;
      } else if (c == 'A') {
        bool large = false, sweep = false;
        if (!read(3, v) || !scan.Flag(&large) || !scan.Flag(&sweep) ||
            !read(2, v + 3)) {
          return bad("arc needs rx ry rotation large-arc sweep x y");
        }
        const Eigen::Vector2d p = origin + Eigen::Vector2d(v[3], v[4]);
        if (pts.empty()) pts.push_back(cur);
        Arc(cur, v[0], v[1], v[2], large, sweep, p, &pts);
        cur = p;
      }
      last_cmd = c;
      if (static_cast<long long>(pts.size()) > options_.max_points) {
        return Error(e, "more than " + std::to_string(options_.max_points) +
                            " stroke points");
      }
    }
    return Emit(e, in, pts, subpath);
  }

  Status Polyline(const tinyxml2::XMLElement* e,
                  const Inherited& in,
                  bool closed) {
    const char* attr = e->Attribute("points");
    if (!attr) {
      Skip(e, "no points");
      return Status::Ok();
    }
    const std::string text = attr;
    NumberScanner scan(text);
    std::vector<Eigen::Vector2d> pts;
    double x, y;
    while (!scan.AtEnd()) {
      if (!scan.Number(&x) || !scan.Number(&y)) {
        return Error(e, "points: expected pairs of numbers at character " +
                            std::to_string(scan.position()));
      }
      pts.emplace_back(x, y);
      if (static_cast<long long>(pts.size()) > options_.max_points) {
        return Error(
            e, "more than " + std::to_string(options_.max_points) + " points");
      }
    }
    if (closed && !pts.empty()) pts.push_back(pts.front());
    return Emit(e, in, pts, 0);
  }

  Status Line(const tinyxml2::XMLElement* e, const Inherited& in) {
    double v[4] = {0, 0, 0, 0};
    const char* names[4] = {"x1", "y1", "x2", "y2"};
    for (int i = 0; i < 4; ++i) {
      const char* a = e->Attribute(names[i]);
      if (!a) continue;
      NumberScanner scan(a);
      if (!scan.Number(&v[i]))
        return Error(e, std::string(names[i]) + " is not a number");
    }
    return Emit(e, in,
                {Eigen::Vector2d(v[0], v[1]), Eigen::Vector2d(v[2], v[3])}, 0);
  }

  const std::string& source_;
  const SvgReadOptions& options_;
  SvgDrawing* drawing_;
  long long total_points_ = 0;
};

}  // namespace

bool SvgReadOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(scale >= 0) || !std::isfinite(scale))
    return fail("scale must be >= 0 (0 = from the file)");
  if (!(flatten_tolerance > 0) || !std::isfinite(flatten_tolerance))
    return fail("flatten_tolerance must be > 0");
  if (max_points < 2) return fail("max_points must be >= 2");
  return true;
}

bool NormalizeSvgColour(const std::string& raw, std::string* out) {
  const std::string text = Lower(Trim(raw));
  static const std::map<std::string, std::string> kNames = {
      {"black", "#000000"},  {"white", "#ffffff"},       {"red", "#ff0000"},
      {"green", "#008000"},  {"lime", "#00ff00"},        {"blue", "#0000ff"},
      {"brown", "#a52a2a"},  {"saddlebrown", "#8b4513"}, {"sienna", "#a0522d"},
      {"olive", "#808000"},  {"darkgreen", "#006400"},   {"orange", "#ffa500"},
      {"yellow", "#ffff00"}, {"purple", "#800080"},      {"gray", "#808080"},
      {"grey", "#808080"}};
  auto named = kNames.find(text);
  if (named != kNames.end()) {
    *out = named->second;
    return true;
  }
  auto hex = [](char c) {
    return std::isxdigit(static_cast<unsigned char>(c)) != 0;
  };
  if (text.size() == 4 && text[0] == '#' &&
      std::all_of(text.begin() + 1, text.end(), hex)) {
    *out = std::string("#") + text[1] + text[1] + text[2] + text[2] + text[3] +
           text[3];
    return true;
  }
  if (text.size() == 7 && text[0] == '#' &&
      std::all_of(text.begin() + 1, text.end(), hex)) {
    *out = text;
    return true;
  }
  if (text.rfind("rgb(", 0) == 0 && text.back() == ')') {
    NumberScanner scan(text.substr(4, text.size() - 5));
    int rgb[3];
    for (int i = 0; i < 3; ++i) {
      double v;
      if (!scan.Number(&v) || v < 0 || v > 255) return false;
      rgb[i] = static_cast<int>(std::lround(v));
    }
    char buf[8];
    std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
    *out = buf;
    return true;
  }
  return false;
}

Status ParseSvgPolylines(const std::string& text,
                         const std::string& source_name,
                         const SvgReadOptions& options,
                         SvgDrawing* drawing) {
  std::string why;
  if (!options.IsValid(&why))
    return Status::InvalidInput("SVG options: " + why);
  // tinyxml2 parses recursively; refuse absurd nesting before handing it over.
  int depth = 0, max_depth = 0;
  for (size_t i = 0; i + 1 < text.size(); ++i) {
    if (text[i] != '<') continue;
    const char n = text[i + 1];
    if (n == '/') {
      --depth;
    } else if (n != '!' && n != '?') {
      const size_t close = text.find('>', i);
      if (close != std::string::npos && text[close - 1] != '/') ++depth;
      max_depth = std::max(max_depth, depth);
      if (max_depth > kMaxDepth) {
        return Status::InvalidInput(source_name +
                                    ": elements nested deeper than " +
                                    std::to_string(kMaxDepth));
      }
    }
  }
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    std::string err = doc.ErrorStr() ? doc.ErrorStr() : "malformed XML";
    return Status::InvalidInput(
        FileLineMessage(source_name, doc.ErrorLineNum(),
                        "not well-formed XML (" + err.substr(0, 120) + ")"));
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  std::string root_name = root && root->Name() ? root->Name() : "";
  if (root_name.find(':') != std::string::npos)
    root_name = root_name.substr(root_name.find(':') + 1);
  if (root_name != "svg") {
    return Status::InvalidInput(source_name + ": the root element is <" +
                                root_name + ">, not <svg>");
  }
  SvgDrawing result;
  double scale = 1.0;
  if (options.units == SvgReadOptions::Units::kMetres) {
    scale = options.scale;
    result.scale_source = "option";
    if (scale == 0) {
      const char* ds = root->Attribute("data-scale");
      if (!ds) {
        return Status::InvalidInput(
            source_name + ": no scale: " + options.missing_scale_hint);
      }
      char* end = nullptr;
      scale = std::strtod(ds, &end);
      if (!(scale > 0) || !std::isfinite(scale) || Trim(end).size() > 0) {
        return Status::InvalidInput(FileLineMessage(
            source_name, root->GetLineNum(),
            std::string("data-scale '") + ds + "' is not a positive number"));
      }
      result.scale_source = "data-scale";
    }
  }
  SvgPolylineBuilder builder(source_name, options, &result);
  Status st = builder.Walk(root);
  if (!st.ok()) return st;
  if (result.polylines.empty() && !options.allow_empty) {
    return Status::InvalidInput(
        source_name +
        ": no strokes (path, polyline or line with two points or more)");
  }
  if (options.units == SvgReadOptions::Units::kMetres) {
    for (SvgPolyline& p : result.polylines) {
      for (auto& q : p.points) q *= scale;
      p.width *= scale;
    }
  }
  result.scale = scale;
  *drawing = std::move(result);
  return Status::Ok();
}

Status ReadSvgPolylines(const std::string& path,
                        const SvgReadOptions& options,
                        SvgDrawing* drawing) {
  std::string text;
  Status s = ReadFileToString(path, &text);
  if (!s.ok()) return s;
  return ParseSvgPolylines(text, path, options, drawing);
}

}  // namespace plantkit
