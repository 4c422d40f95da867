#include "plantkit/geometry/bspline_surface.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>

#include "bspline_basis.h"
#include "plantkit/data_formats/check.h"

namespace plantkit {

namespace {

using internal::kMaxDegree;

void CheckKnots(const std::vector<double>& knots,
                int count,
                int degree,
                const char* direction) {
  PLANTKIT_CHECK(degree >= 1 && degree <= kMaxDegree)
      << "degree_" << direction << " must be 1, 2 or 3, got " << degree;
  PLANTKIT_CHECK(count >= degree + 1) << count << " control points along "
                                      << direction << " for degree " << degree;
  PLANTKIT_CHECK(static_cast<int>(knots.size()) == count + degree + 1)
      << knots.size() << " knots along " << direction << " (need "
      << count + degree + 1 << ")";
  for (int i = 0; i <= degree; ++i) {
    PLANTKIT_CHECK(knots[i] == 0.0 && knots[count + i] == 1.0)
        << "knots along " << direction << " must be clamped on [0, 1]";
  }
  for (size_t i = 1; i < knots.size(); ++i) {
    PLANTKIT_CHECK(knots[i] >= knots[i - 1])
        << "knots along " << direction << " must not decrease";
  }
}

std::vector<double> UniformKnots(int count, int degree) {
  std::vector<double> k(count + degree + 1, 0.0);
  const int interior = count - degree - 1;
  for (int j = 1; j <= interior; ++j)
    k[degree + j] = static_cast<double>(j) / (interior + 1);
  for (int i = count; i < count + degree + 1; ++i) k[i] = 1.0;
  return k;
}

// Parameters of `count` rows averaged over `lines` lines of the grid
// (chord lengths along each line, normalized; lines of zero length, such as
// a collapsed edge, are left out).
std::vector<double> AveragedParameters(const std::vector<Eigen::Vector3d>& grid,
                                       int count,
                                       int lines,
                                       int stride_row,
                                       int stride_line,
                                       const char* direction) {
  std::vector<double> params(count, 0.0);
  int used = 0;
  std::vector<double> chord(count, 0.0);
  for (int l = 0; l < lines; ++l) {
    double total = 0.0;
    for (int k = 1; k < count; ++k) {
      total += (grid[k * stride_row + l * stride_line] -
                grid[(k - 1) * stride_row + l * stride_line])
                   .norm();
      chord[k] = total;
    }
    PLANTKIT_CHECK(std::isfinite(total)) << "non-finite grid coordinates";
    if (total <= 0.0) continue;
    for (int k = 1; k < count; ++k) params[k] += chord[k] / total;
    ++used;
  }
  PLANTKIT_CHECK(used > 0) << "every grid line along " << direction
                           << " has zero length";
  for (int k = 1; k < count - 1; ++k) params[k] /= used;
  params[count - 1] = 1.0;
  for (int k = 1; k < count; ++k) {
    PLANTKIT_CHECK(params[k] > params[k - 1])
        << "grid rows " << k - 1 << " and " << k << " along " << direction
        << " coincide";
  }
  return params;
}

std::vector<double> AveragedKnots(const std::vector<double>& params, int p) {
  const int count = static_cast<int>(params.size());
  const int n = count - 1;
  std::vector<double> k(count + p + 1, 0.0);
  for (int j = 1; j <= n - p; ++j) {
    double sum = 0.0;
    for (int i = j; i <= j + p - 1; ++i) sum += params[i];
    k[j + p] = sum / p;
  }
  for (int i = count; i < count + p + 1; ++i) k[i] = 1.0;
  return k;
}

// Collocation matrix N_j(params[k]) of a clamped basis.
Eigen::MatrixXd Collocation(const std::vector<double>& knots,
                            const std::vector<double>& params,
                            int p) {
  const int count = static_cast<int>(params.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(count, count);
  double basis[kMaxDegree + 1];
  for (int k = 0; k < count; ++k) {
    const int span = internal::FindKnotSpan(knots, count - 1, p, params[k]);
    internal::BasisFunctions(knots, span, params[k], p, basis, nullptr);
    for (int j = 0; j <= p; ++j) a(k, span - p + j) = basis[j];
  }
  return a;
}

}  // namespace

BSplineSurface::BSplineSurface(int degree_u,
                               int degree_v,
                               std::vector<double> knots_u,
                               std::vector<double> knots_v,
                               int num_u,
                               int num_v,
                               std::vector<Eigen::Vector3d> control_points)
    : degree_u_(degree_u),
      degree_v_(degree_v),
      num_u_(num_u),
      num_v_(num_v),
      knots_u_(std::move(knots_u)),
      knots_v_(std::move(knots_v)),
      control_points_(std::move(control_points)) {
  CheckKnots(knots_u_, num_u_, degree_u_, "u");
  CheckKnots(knots_v_, num_v_, degree_v_, "v");
  PLANTKIT_CHECK(static_cast<long long>(control_points_.size()) ==
                 static_cast<long long>(num_u_) * num_v_)
      << control_points_.size() << " control points for a " << num_u_ << " x "
      << num_v_ << " net";
  for (const Eigen::Vector3d& c : control_points_)
    PLANTKIT_CHECK(c.allFinite()) << "non-finite control point";
}

BSplineSurface BSplineSurface::Uniform(
    int degree_u,
    int degree_v,
    int num_u,
    int num_v,
    std::vector<Eigen::Vector3d> control_points) {
  PLANTKIT_CHECK(num_u >= degree_u + 1 && num_v >= degree_v + 1 &&
                 degree_u >= 1 && degree_v >= 1)
      << "a " << num_u << " x " << num_v << " net for degrees " << degree_u
      << ", " << degree_v;
  return BSplineSurface(degree_u, degree_v, UniformKnots(num_u, degree_u),
                        UniformKnots(num_v, degree_v), num_u, num_v,
                        std::move(control_points));
}

BSplineSurface BSplineSurface::Interpolate(
    const std::vector<Eigen::Vector3d>& grid,
    int num_u,
    int num_v,
    int degree_u,
    int degree_v) {
  PLANTKIT_CHECK(num_u >= 2 && num_v >= 2)
      << "the grid is " << num_u << " x " << num_v << " (need at least 2 x 2)";
  PLANTKIT_CHECK(static_cast<long long>(grid.size()) ==
                 static_cast<long long>(num_u) * num_v)
      << grid.size() << " points for a " << num_u << " x " << num_v << " grid";
  PLANTKIT_CHECK(degree_u >= 1 && degree_u <= kMaxDegree && degree_v >= 1 &&
                 degree_v <= kMaxDegree)
      << "degrees must be 1, 2 or 3, got " << degree_u << ", " << degree_v;
  const int pu = std::min(degree_u, num_u - 1);
  const int pv = std::min(degree_v, num_v - 1);
  std::vector<double> params_u =
      AveragedParameters(grid, num_u, num_v, num_v, 1, "u");
  std::vector<double> params_v =
      AveragedParameters(grid, num_v, num_u, 1, num_v, "v");
  std::vector<double> knots_u = AveragedKnots(params_u, pu);
  std::vector<double> knots_v = AveragedKnots(params_v, pv);

  // Curve interpolation along u for every column, then along v for every
  // row of the result (the collocation matrix is the same for all lines).
  Eigen::MatrixXd q(num_u, 3 * num_v);
  for (int i = 0; i < num_u; ++i)
    for (int j = 0; j < num_v; ++j)
      q.block<1, 3>(i, 3 * j) = grid[i * num_v + j].transpose();
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu_u(
      Collocation(knots_u, params_u, pu));
  const Eigen::MatrixXd r = lu_u.solve(q);  // num_u x 3 num_v
  Eigen::MatrixXd rt(num_v, 3 * num_u);
  for (int i = 0; i < num_u; ++i)
    for (int j = 0; j < num_v; ++j)
      rt.block<1, 3>(j, 3 * i) = r.block<1, 3>(i, 3 * j);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu_v(
      Collocation(knots_v, params_v, pv));
  const Eigen::MatrixXd pt = lu_v.solve(rt);  // num_v x 3 num_u
  std::vector<Eigen::Vector3d> net(static_cast<size_t>(num_u) * num_v);
  for (int i = 0; i < num_u; ++i)
    for (int j = 0; j < num_v; ++j)
      net[i * num_v + j] = pt.block<1, 3>(j, 3 * i).transpose();
  PLANTKIT_CHECK(pt.allFinite()) << "internal: singular interpolation system";
  BSplineSurface s(pu, pv, std::move(knots_u), std::move(knots_v), num_u, num_v,
                   std::move(net));
  s.params_u_ = std::move(params_u);
  s.params_v_ = std::move(params_v);
  return s;
}

Eigen::Vector3d BSplineSurface::Evaluate(double u, double v) const {
  Eigen::Vector3d p;
  Evaluate(u, v, &p, nullptr, nullptr);
  return p;
}

void BSplineSurface::Evaluate(double u,
                              double v,
                              Eigen::Vector3d* point,
                              Eigen::Vector3d* du,
                              Eigen::Vector3d* dv) const {
  PLANTKIT_CHECK(!control_points_.empty()) << "the surface is empty";
  u = std::min(1.0, std::max(0.0, u));
  v = std::min(1.0, std::max(0.0, v));
  const int su = internal::FindKnotSpan(knots_u_, num_u_ - 1, degree_u_, u);
  const int sv = internal::FindKnotSpan(knots_v_, num_v_ - 1, degree_v_, v);
  double nu[kMaxDegree + 1], dnu[kMaxDegree + 1];
  double nv[kMaxDegree + 1], dnv[kMaxDegree + 1];
  internal::BasisFunctions(knots_u_, su, u, degree_u_, nu, dnu);
  internal::BasisFunctions(knots_v_, sv, v, degree_v_, nv, dnv);
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  Eigen::Vector3d su_d = Eigen::Vector3d::Zero();
  Eigen::Vector3d sv_d = Eigen::Vector3d::Zero();
  for (int a = 0; a <= degree_u_; ++a) {
    Eigen::Vector3d row = Eigen::Vector3d::Zero();
    Eigen::Vector3d row_dv = Eigen::Vector3d::Zero();
    for (int b = 0; b <= degree_v_; ++b) {
      const Eigen::Vector3d& c =
          control_point(su - degree_u_ + a, sv - degree_v_ + b);
      row += nv[b] * c;
      row_dv += dnv[b] * c;
    }
    s += nu[a] * row;
    su_d += dnu[a] * row;
    sv_d += nu[a] * row_dv;
  }
  if (point) *point = s;
  if (du) *du = su_d;
  if (dv) *dv = sv_d;
}

Eigen::Vector3d BSplineSurface::Normal(double u, double v) const {
  u = std::min(1.0, std::max(0.0, u));
  v = std::min(1.0, std::max(0.0, v));
  Eigen::Vector3d du, dv;
  Evaluate(u, v, nullptr, &du, &dv);
  Eigen::Vector3d n = du.cross(dv);
  const double scale = std::max(1e-300, du.squaredNorm() + dv.squaredNorm());
  // A collapsed edge has a vanishing cross product: step toward the middle
  // of the patch until the normal is defined (the limit normal).
  for (double t = 1e-6; n.squaredNorm() <= 1e-20 * scale && t <= 0.5;
       t *= 10.0) {
    Evaluate(u + (0.5 - u) * t, v + (0.5 - v) * t, nullptr, &du, &dv);
    n = du.cross(dv);
  }
  const double norm = n.norm();
  return norm > 0.0 ? Eigen::Vector3d(n / norm) : Eigen::Vector3d::UnitZ();
}

void BSplineSurface::Tessellate(int segments_u,
                                int segments_v,
                                TriangleMesh* mesh) const {
  PLANTKIT_CHECK(mesh != nullptr) << "mesh is null";
  PLANTKIT_CHECK(segments_u >= 1 && segments_v >= 1 && segments_u <= 100000 &&
                 segments_v <= 100000 &&
                 static_cast<long long>(segments_u + 1) * (segments_v + 1) <
                     (1LL << 31))
      << "segments " << segments_u << " x " << segments_v
      << " (each must be in [1, 100000])";
  const int ru = segments_u + 1;
  const int rv = segments_v + 1;
  TriangleMesh out;
  out.positions.resize(static_cast<size_t>(ru) * rv);
  out.normals.resize(out.positions.size());
  out.uvs.resize(out.positions.size());
  for (int i = 0; i < ru; ++i) {
    const double u = static_cast<double>(i) / segments_u;
    for (int j = 0; j < rv; ++j) {
      const double v = static_cast<double>(j) / segments_v;
      const size_t k = static_cast<size_t>(i) * rv + j;
      out.positions[k] = Evaluate(u, v).cast<float>();
      out.normals[k] = Normal(u, v).cast<float>();
      out.uvs[k] =
          Eigen::Vector2f(static_cast<float>(u), static_cast<float>(v));
    }
  }
  out.indices.reserve(static_cast<size_t>(6) * segments_u * segments_v);
  for (int i = 0; i < segments_u; ++i) {
    for (int j = 0; j < segments_v; ++j) {
      const std::uint32_t v00 = i * rv + j;
      const std::uint32_t v10 = v00 + rv;
      const std::uint32_t v01 = v00 + 1;
      const std::uint32_t v11 = v10 + 1;
      // +u then +v turns counter-clockwise about dS/du x dS/dv.
      out.indices.insert(out.indices.end(), {v00, v10, v11, v00, v11, v01});
    }
  }
  *mesh = std::move(out);
}

}  // namespace plantkit
