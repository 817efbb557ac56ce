#include "slam/scan_normals.hpp"

#include <cmath>

namespace testbed::slam {

namespace {

double Distance2(const MatchPoint& a, const MatchPoint& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}

// The last index reached from i stepping by `dir` (+1 or -1) while the returns stay within
// `radius` of point i and no consecutive pair is further apart than `gap`.
std::size_t Reach(const std::vector<MatchPoint>& p, std::size_t i, int dir, double radius2,
                  double gap2) {
  std::size_t j = i;
  while (true) {
    if (dir < 0 && j == 0) break;
    const std::size_t k = dir < 0 ? j - 1 : j + 1;
    if (k >= p.size()) break;
    if (Distance2(p[k], p[j]) > gap2 || Distance2(p[k], p[i]) > radius2) break;
    j = k;
  }
  return j;
}

}  // namespace

void EstimateNormals(double radius, double aspect, const std::vector<unsigned char>& open_ends,
                     std::vector<MatchPoint>* points) {
  std::vector<MatchPoint>& p = *points;
  const double radius2 = radius * radius, gap2 = 0.25 * radius2;
  // An end where the surface runs out of range counts as a side.
  const auto open = [&](std::size_t k, unsigned char side) {
    return !open_ends.empty() && (open_ends[k] & side) != 0;
  };
  // Only x and y are read, so each normal is written in place.
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i].nx = p[i].ny = 0.0;
    const std::size_t lo = Reach(p, i, -1, radius2, gap2), hi = Reach(p, i, +1, radius2, gap2);
    const bool before = i - lo >= 2 || open(lo, kOpenBefore);
    const bool after = hi - i >= 2 || open(hi, kOpenAfter);
    if (!before || !after || hi - lo < 3) continue;
    // The line through the stretch: the principal axes of its scatter matrix.
    double mx = 0.0, my = 0.0;
    for (std::size_t k = lo; k <= hi; ++k) {
      mx += p[k].x;
      my += p[k].y;
    }
    const double n = static_cast<double>(hi - lo + 1);
    mx /= n;
    my /= n;
    double sxx = 0.0, sxy = 0.0, syy = 0.0;
    for (std::size_t k = lo; k <= hi; ++k) {
      const double dx = p[k].x - mx, dy = p[k].y - my;
      sxx += dx * dx;
      sxy += dx * dy;
      syy += dy * dy;
    }
    // Eigenvalues of [[sxx, sxy], [sxy, syy]]: the larger along the line, the smaller across.
    const double half_trace = 0.5 * (sxx + syy);
    const double root = std::hypot(0.5 * (sxx - syy), sxy);
    const double along = half_trace + root, across = half_trace - root;
    if (!(along > 0.0) || across > aspect * aspect * along) continue;
    // The normal is the eigenvector of the smaller eigenvalue; the line's direction is at angle
    // 0.5 atan2(2 sxy, sxx - syy).
    const double line = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
    p[i].nx = -std::sin(line);
    p[i].ny = std::cos(line);
  }
}

}  // namespace testbed::slam
