#include "slam/loop_pose_graph.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/Sparse>
#include <cassert>
#include <cmath>

namespace testbed::slam {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// The error of the relative pose Between(a, b) against measurement m (in a's frame), and its
// Jacobians with respect to a and b (Grisetti et al., "A tutorial on graph-based SLAM", eq. (30)
// ff., with the error's rotation taken as m^-1 * (a^-1 * b)).
void EdgeError(const Pose2& a, const Pose2& b, const Pose2& m, Vec3* e, Mat3* ja, Mat3* jb) {
  const double ca = std::cos(a.theta), sa = std::sin(a.theta);
  const double cm = std::cos(m.theta), sm = std::sin(m.theta);
  const double dx = b.x - a.x, dy = b.y - a.y;
  // a^-1 * b's translation, in a's frame.
  const double rx = ca * dx + sa * dy, ry = -sa * dx + ca * dy;
  const double tx = rx - m.x, ty = ry - m.y;
  *e << cm * tx + sm * ty, -sm * tx + cm * ty, NormalizeAngle(b.theta - a.theta - m.theta);
  Eigen::Matrix2d rm_t;  // R_m^T
  rm_t << cm, sm, -sm, cm;
  Eigen::Matrix2d ra_t;  // R_a^T
  ra_t << ca, sa, -sa, ca;
  Eigen::Vector2d dra_t;  // d(R_a^T)/d(theta_a) * (t_b - t_a)
  dra_t << -sa * dx + ca * dy, -ca * dx - sa * dy;
  ja->setZero();
  ja->topLeftCorner<2, 2>() = -rm_t * ra_t;
  ja->topRightCorner<2, 1>() = rm_t * dra_t;
  (*ja)(2, 2) = -1.0;
  jb->setZero();
  jb->topLeftCorner<2, 2>() = rm_t * ra_t;
  (*jb)(2, 2) = 1.0;
}

struct Edge {
  std::size_t i, j;  // path indices
  Pose2 measurement;
  Mat3 information;
};

void AddBlock(std::vector<Eigen::Triplet<double>>* t, long row, long col, const Mat3& m) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) t->emplace_back(row + r, col + c, m(r, c));
}

}  // namespace

std::vector<StampedPose> OptimiseLoopPath(const std::vector<StampedPose>& path, std::size_t from,
                                          const Pose2& relative, const Mat3& s,
                                          const MotionModel& motion, int iterations) {
  assert(from < path.size());
  std::vector<StampedPose> out = path;
  const std::size_t last = path.size() - 1;
  if (from == last) return out;
  std::vector<Edge> edges;
  for (std::size_t j = from + 1; j <= last; ++j) {
    const Mat3 q = motion.RelativeCovariance(DecomposeMotion(path[j - 1].pose, path[j].pose));
    edges.push_back({j - 1, j, Between(path[j - 1].pose, path[j].pose), q.inverse()});
  }
  edges.push_back({from, last, relative, s.inverse()});
  // Variables: poses from + 1 .. last, three each; path[from] is the anchor.
  const long n = static_cast<long>(last - from) * 3;
  const auto var = [from](std::size_t k) { return static_cast<long>(k - from - 1) * 3; };
  for (int it = 0; it < iterations; ++it) {
    std::vector<Eigen::Triplet<double>> triplets;
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
    for (const Edge& edge : edges) {
      Vec3 e;
      Mat3 ja, jb;
      EdgeError(out[edge.i].pose, out[edge.j].pose, edge.measurement, &e, &ja, &jb);
      const Mat3& w = edge.information;
      if (edge.i > from) {
        AddBlock(&triplets, var(edge.i), var(edge.i), ja.transpose() * w * ja);
        b.segment<3>(var(edge.i)) += ja.transpose() * w * e;
        AddBlock(&triplets, var(edge.i), var(edge.j), ja.transpose() * w * jb);
        AddBlock(&triplets, var(edge.j), var(edge.i), jb.transpose() * w * ja);
      }
      AddBlock(&triplets, var(edge.j), var(edge.j), jb.transpose() * w * jb);
      b.segment<3>(var(edge.j)) += jb.transpose() * w * e;
    }
    Eigen::SparseMatrix<double> h(n, n);
    h.setFromTriplets(triplets.begin(), triplets.end());
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(h);
    if (solver.info() != Eigen::Success) break;  // singular: keep the last good path
    const Eigen::VectorXd dx = solver.solve(-b);
    for (std::size_t k = from + 1; k <= last; ++k) {
      Pose2& p = out[k].pose;
      p.x += dx(var(k));
      p.y += dx(var(k) + 1);
      p.theta = NormalizeAngle(p.theta + dx(var(k) + 2));
    }
    if (dx.lpNorm<Eigen::Infinity>() < 1e-6) break;
  }
  return out;
}

}  // namespace testbed::slam
