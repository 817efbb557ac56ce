#include "sim/render/depth_noise.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace testbed::sim {

std::string ValidateDepthNoiseOptions(const DepthNoiseOptions& o) {
  std::ostringstream why;
  if (!(o.axial_sigma_coeff >= 0.0))
    why << "axial_sigma_coeff (" << o.axial_sigma_coeff << ") must be >= 0";
  else if (!(o.focal_px > 0.0))
    why << "focal_px (" << o.focal_px << ") must be > 0";
  else if (!(o.baseline_m > 0.0))
    why << "baseline_m (" << o.baseline_m << ") must be > 0";
  else if (!(o.subpixel_steps > 0.0))
    why << "subpixel_steps (" << o.subpixel_steps << ") must be > 0";
  else if (!(o.min_range_m >= 0.0))
    why << "min_range_m (" << o.min_range_m << ") must be >= 0";
  else if (!(o.min_range_m < o.max_range_m)) {
    why << "min_range_m (" << o.min_range_m << ") must be below max_range_m (" << o.max_range_m
        << ")";
  } else if (!(o.edge_jump_ratio > 0.0)) {
    why << "edge_jump_ratio (" << o.edge_jump_ratio << ") must be > 0";
  } else if (o.edge_radius_px < 0 || o.edge_radius_px > 16) {
    why << "edge_radius_px (" << o.edge_radius_px << ") must be in 0..16";
  } else if (!(o.max_incidence_deg > 0.0 && o.max_incidence_deg <= 90.0)) {
    why << "max_incidence_deg (" << o.max_incidence_deg << ") must be in (0, 90]";
  } else if (!(o.dropout_probability >= 0.0 && o.dropout_probability <= 1.0)) {
    why << "dropout_probability (" << o.dropout_probability << ") must be in [0, 1]";
  }
  return why.str();
}

double QuantiseDepth(const DepthNoiseOptions& o, double z) {
  if (!(z > 0.0)) return 0.0;
  const double fb = o.focal_px * o.baseline_m;  // px m
  const double disparity = std::floor(fb / z * o.subpixel_steps + 0.5) / o.subpixel_steps;
  return disparity > 0.0 ? fb / disparity : 0.0;  // disparity 0: beyond what the device resolves
}

namespace {

// Marks pixels the projector cannot light. With the projector at +b along the optical x axis, a
// point at column u and depth z is seen by the projector at column p = u - fx b / z. Walking a row
// from the projector's side (right to left), a point whose p is not left of every p seen so far
// lies behind a nearer surface along the projector's ray (the ordering constraint of rectified
// stereo).
void MarkProjectorShadow(const hal::DepthFrame& frame, double baseline_m, std::vector<char>* lost) {
  const hal::CameraIntrinsics& k = frame.intrinsics;
  const double fb = k.fx * baseline_m;
  for (int v = 0; v < k.height; ++v) {
    const float* row = frame.depth_m.data() + static_cast<std::size_t>(v) * k.width;
    double min_p = std::numeric_limits<double>::infinity();
    for (int u = k.width - 1; u >= 0; --u) {
      if (row[u] <= 0.0f) continue;  // nothing there: lights nothing, shadows nothing
      const double p = u - fb / row[u];
      if (p > min_p) (*lost)[static_cast<std::size_t>(v) * k.width + u] = 1;
      min_p = std::min(min_p, p);
    }
  }
}

// Is there a depth jump between neighbouring pixels of depths a and b? Symmetric; a pixel with
// nothing there (0) is infinitely far, so next to a valid pixel it is always a jump.
inline bool IsJump(float a, float b, float ratio) {
  if (a <= 0.0f || b <= 0.0f) return (a > 0.0f) != (b > 0.0f);
  return std::abs(a - b) > ratio * std::min(a, b);
}

// Marks both pixels of every jumping pair of 8-neighbours, then grows the marks by radius - 1
// pixels (Chebyshev distance, separable): every pixel within `radius` of a jump is lost.
void MarkEdges(const hal::DepthFrame& frame, float ratio, int radius, std::vector<char>* lost,
               std::vector<char>* edge_scratch, std::vector<char>* grown_scratch) {
  const int w = frame.intrinsics.width, h = frame.intrinsics.height;
  const float* z = frame.depth_m.data();
  std::vector<char>& edge = *edge_scratch;
  edge.assign(frame.depth_m.size(), 0);
  auto pair = [&](std::size_t i, std::size_t j) {
    if (IsJump(z[i], z[j], ratio)) {
      if (z[i] > 0.0f) edge[i] = 1;
      if (z[j] > 0.0f) edge[j] = 1;
    }
  };
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      if (u + 1 < w) pair(i, i + 1);
      if (v + 1 < h) {
        pair(i, i + w);
        if (u + 1 < w) pair(i, i + w + 1);
        if (u > 0) pair(i, i + w - 1);
      }
    }
  }
  const int grow = radius - 1;
  if (grow > 0) {
    std::vector<char>& rows = *grown_scratch;
    rows.assign(edge.size(), 0);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        if (!edge[static_cast<std::size_t>(v) * w + u]) continue;
        for (int uu = std::max(0, u - grow); uu <= std::min(w - 1, u + grow); ++uu) {
          rows[static_cast<std::size_t>(v) * w + uu] = 1;
        }
      }
    }
    std::fill(edge.begin(), edge.end(), 0);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        if (!rows[static_cast<std::size_t>(v) * w + u]) continue;
        for (int vv = std::max(0, v - grow); vv <= std::min(h - 1, v + grow); ++vv) {
          edge[static_cast<std::size_t>(vv) * w + u] = 1;
        }
      }
    }
  }
  for (std::size_t i = 0; i < edge.size(); ++i) {
    if (edge[i] && z[i] > 0.0f) (*lost)[i] = 1;
  }
}

// Marks pixels seen at more than the maximum incidence angle. The pixel's point is P = z (a_u, b_v,
// 1) with a_u = (u - cx) / fx, b_v = (v - cy) / fy; the surface's tangents are the differences of P
// between the same-surface neighbours along the row and the column (central where both are on the
// surface, one-sided where one is), the normal their cross product, and the test
// |n . P| < cos(max) |n| |P| is done on squares.
void MarkGrazing(const hal::DepthFrame& frame, double max_incidence_deg, float ratio,
                 std::vector<char>* lost) {
  const hal::CameraIntrinsics& k = frame.intrinsics;
  const int w = k.width, h = k.height;
  const float* z = frame.depth_m.data();
  std::vector<double> a(w), b(h);
  for (int u = 0; u < w; ++u) a[u] = (u - k.cx) / k.fx;
  for (int v = 0; v < h; ++v) b[v] = (v - k.cy) / k.fy;
  const double c = std::cos(max_incidence_deg * M_PI / 180.0), min_cos_sq = c * c;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const float z0 = z[i];
      if (z0 <= 0.0f || (*lost)[i]) continue;  // already lost: no need for its normal
      // Neighbours along the row (u0 < u1) and the column (v0 < v1) on the same surface.
      const bool left = u > 0 && !IsJump(z0, z[i - 1], ratio);
      const bool right = u + 1 < w && !IsJump(z0, z[i + 1], ratio);
      const bool up = v > 0 && !IsJump(z0, z[i - w], ratio);
      const bool down = v + 1 < h && !IsJump(z0, z[i + w], ratio);
      // A pixel that jumps from both neighbours along a row or a column is a one-pixel sliver (or a
      // surface so oblique that its depth jumps from pixel to pixel): no normal, and no return
      // either, since the device correlates a window of several pixels.
      if ((!left && !right) || (!up && !down)) {
        (*lost)[i] = 1;
        continue;
      }
      const int u0 = left ? u - 1 : u, u1 = right ? u + 1 : u;
      const std::size_t i0 = i - (u - u0), i1 = i + (u1 - u);
      const double zl = z[i0], zr = z[i1];
      const double tu[3] = {zr * a[u1] - zl * a[u0], b[v] * (zr - zl), zr - zl};
      const int v0 = up ? v - 1 : v, v1 = down ? v + 1 : v;
      const double zu = z[i - static_cast<std::size_t>(v - v0) * w];
      const double zd = z[i + static_cast<std::size_t>(v1 - v) * w];
      const double tv[3] = {a[u] * (zd - zu), zd * b[v1] - zu * b[v0], zd - zu};
      const double n[3] = {tu[1] * tv[2] - tu[2] * tv[1], tu[2] * tv[0] - tu[0] * tv[2],
                           tu[0] * tv[1] - tu[1] * tv[0]};
      // P / z0 = (a_u, b_v, 1): the ray, whose length cancels from both sides.
      const double dot = n[0] * a[u] + n[1] * b[v] + n[2];
      const double nn = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
      const double rr = a[u] * a[u] + b[v] * b[v] + 1.0;
      if (dot * dot < min_cos_sq * nn * rr) (*lost)[i] = 1;
    }
  }
}

// Marks pixels whose clean depth is so far outside the range that no noise brings them back: more
// than 10 sigma of axial noise plus half a quantisation step beyond a limit (probability 1.5e-23).
// They would end up 0 anyway; marking them first saves their normals and random draws.
void MarkOutOfRange(const DepthNoiseOptions& o, const hal::DepthFrame& frame,
                    std::vector<char>* lost) {
  const double fb = o.focal_px * o.baseline_m;
  for (std::size_t i = 0; i < frame.depth_m.size(); ++i) {
    const double z = frame.depth_m[i];
    if (z <= 0.0) continue;
    double margin = 0.0;
    if (o.axial_noise) margin += 10.0 * o.axial_sigma_coeff * z * z;
    if (o.quantisation) margin += z * z / (o.subpixel_steps * fb);  // a whole step, to be safe
    if (z - margin > o.max_range_m || z + margin < o.min_range_m) (*lost)[i] = 1;
  }
}

}  // namespace

DepthNoise::DepthNoise(const DepthNoiseOptions& options) : options_(options) {
  assert(ValidateDepthNoiseOptions(options_).empty());
}

void DepthNoise::Apply(std::mt19937_64* rng, hal::DepthFrame* frame) {
  const DepthNoiseOptions& o = options_;
  assert(frame->depth_m.size() ==
         static_cast<std::size_t>(frame->intrinsics.width) * frame->intrinsics.height);
  const float ratio = static_cast<float>(o.edge_jump_ratio);
  // 1. What the sensor cannot measure, decided on the clean geometry before any value changes.
  lost_.assign(frame->depth_m.size(), 0);
  if (o.range_limits) MarkOutOfRange(o, *frame, &lost_);
  if (o.projector_shadow) MarkProjectorShadow(*frame, o.baseline_m, &lost_);
  if (o.edge_dropout && o.edge_radius_px > 0) {
    MarkEdges(*frame, ratio, o.edge_radius_px, &lost_, &edge_, &grown_);
  }
  if (o.grazing_dropout && o.max_incidence_deg < 90.0) {
    MarkGrazing(*frame, o.max_incidence_deg, ratio, &lost_);
  }

  // 5. Random dropout: rather than a uniform draw per pixel, the gaps between lost pixels are drawn
  // (geometric, the same per-pixel probability), one draw per lost pixel.
  const std::size_t n = frame->depth_m.size();
  const bool dropout = o.random_dropout && o.dropout_probability > 0.0;
  const bool drop_all = dropout && o.dropout_probability >= 1.0;
  std::geometric_distribution<std::size_t> gap(dropout && !drop_all ? o.dropout_probability : 0.5);
  std::size_t next_drop = dropout && !drop_all ? gap(*rng) : n;

  // 2.-4. Per pixel, in row-major order: the draws depend only on the image and the seed.
  const double fb = o.focal_px * o.baseline_m;
  for (std::size_t i = 0; i < n; ++i) {
    double z = frame->depth_m[i];
    const bool dropped = drop_all || i == next_drop;
    if (i == next_drop) next_drop = i + 1 + gap(*rng);
    if (z <= 0.0 || lost_[i] || dropped) {
      frame->depth_m[i] = 0.0f;
      continue;
    }
    if (o.axial_noise) z += o.axial_sigma_coeff * z * z * unit_normal_(*rng);
    if (o.quantisation && z > 0.0) {
      // QuantiseDepth inlined; the disparity is positive, so floor(x + 0.5) rounds it.
      const double disparity = std::floor(fb / z * o.subpixel_steps + 0.5) / o.subpixel_steps;
      z = disparity > 0.0 ? fb / disparity : 0.0;
    }
    if (o.range_limits && (z < o.min_range_m || z > o.max_range_m)) z = 0.0;
    frame->depth_m[i] = z > 0.0 ? static_cast<float>(z) : 0.0f;
  }
}

void ApplyDepthNoise(const DepthNoiseOptions& options, std::mt19937_64* rng,
                     hal::DepthFrame* frame) {
  DepthNoise(options).Apply(rng, frame);
}

}  // namespace testbed::sim
