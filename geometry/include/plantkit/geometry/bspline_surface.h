#ifndef PLANTKIT_GEOMETRY_BSPLINE_SURFACE_H_
#define PLANTKIT_GEOMETRY_BSPLINE_SURFACE_H_

#include <Eigen/Core>
#include <vector>

#include "plantkit/data_formats/triangle_mesh.h"

namespace plantkit {

/// A clamped tensor-product B-spline surface S(u, v) over [0, 1]^2 (The NURBS
/// Book, section 3.4): leaf blades, petals, receptacles. The control net has
/// num_u rows along u and num_v columns along v, stored row by row
/// (control_point(i, j) = control_points()[i * num_v + j]).
class BSplineSurface {
 public:
  BSplineSurface() = default;

  /// Surface from degrees (1..3 each), clamped knot vectors (num_u + degree_u
  /// + 1 and num_v + degree_v + 1 knots, non-decreasing, degree + 1 zeros and
  /// ones at the ends) and the row-major control net [m]. Throws
  /// std::invalid_argument otherwise.
  BSplineSurface(int degree_u,
                 int degree_v,
                 std::vector<double> knots_u,
                 std::vector<double> knots_v,
                 int num_u,
                 int num_v,
                 std::vector<Eigen::Vector3d> control_points);

  /// The same with uniform clamped knots in each direction.
  static BSplineSurface Uniform(int degree_u,
                                int degree_v,
                                int num_u,
                                int num_v,
                                std::vector<Eigen::Vector3d> control_points);

  /// Global interpolation of a num_u x num_v grid of points (row-major, at
  /// least 2 x 2): parameters by averaged chord lengths over the rows and
  /// columns, knots by averaging (The NURBS Book, section 9.2.5). Degrees
  /// drop to the counts - 1 when the grid is smaller than degree + 1. Throws
  /// std::invalid_argument for a bad grid, degree or coincident neighbours.
  static BSplineSurface Interpolate(const std::vector<Eigen::Vector3d>& grid,
                                    int num_u,
                                    int num_v,
                                    int degree_u = 3,
                                    int degree_v = 3);

  bool empty() const { return control_points_.empty(); }
  int degree_u() const { return degree_u_; }
  int degree_v() const { return degree_v_; }
  int num_u() const { return num_u_; }
  int num_v() const { return num_v_; }
  const std::vector<double>& knots_u() const { return knots_u_; }
  const std::vector<double>& knots_v() const { return knots_v_; }
  const std::vector<Eigen::Vector3d>& control_points() const {
    return control_points_;
  }
  const Eigen::Vector3d& control_point(int i, int j) const {
    return control_points_[i * num_v_ + j];
  }
  /// Parameters of the interpolated grid rows (u) and columns (v); empty for
  /// a surface built from its control net.
  const std::vector<double>& parameters_u() const { return params_u_; }
  const std::vector<double>& parameters_v() const { return params_v_; }

  /// [m] point at (u, v), both clamped to [0, 1].
  Eigen::Vector3d Evaluate(double u, double v) const;
  /// Point and partial derivatives dS/du, dS/dv [m per unit parameter]; any
  /// output may be nullptr.
  void Evaluate(double u,
                double v,
                Eigen::Vector3d* point,
                Eigen::Vector3d* du,
                Eigen::Vector3d* dv) const;
  /// Unit normal dS/du x dS/dv. Where that vanishes (a collapsed edge, e.g.
  /// the tip of a leaf) the normal of a point moved slightly inside.
  Eigen::Vector3d Normal(double u, double v) const;

  /// Triangulates the surface on a regular (segments_u + 1) x (segments_v + 1)
  /// grid of parameters (segments >= 1 each): positions, unit normals and
  /// UVs (u, v) per vertex, two triangles per cell, counter-clockwise seen
  /// from the side the normal points to. Vertex (i, j) is i * (segments_v +
  /// 1) + j. Replaces *mesh.
  void Tessellate(int segments_u, int segments_v, TriangleMesh* mesh) const;

 private:
  int degree_u_ = 0;
  int degree_v_ = 0;
  int num_u_ = 0;
  int num_v_ = 0;
  std::vector<double> knots_u_;
  std::vector<double> knots_v_;
  std::vector<Eigen::Vector3d> control_points_;
  std::vector<double> params_u_;
  std::vector<double> params_v_;
};

}  // namespace plantkit

#endif  // PLANTKIT_GEOMETRY_BSPLINE_SURFACE_H_
