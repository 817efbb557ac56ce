#include "sim/render/ground_truth_grid.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace testbed::sim {
namespace {

// Overlaps shorter than this (metres) do not count: a box face lying on a cell border touches the
// neighbouring cell without covering any of it, whatever the rounding of pos +- size.
constexpr double kMinOverlap = 1e-6;
constexpr double kMaxCells = 1e8;

struct Point2 {
  double x, y;
};

// The slab cut of one geom, projected on the floor: a disc or a convex polygon (counter-clockwise).
struct Footprint {
  bool is_disc = false;
  Point2 centre{0.0, 0.0};
  double radius = 0.0;
  std::vector<Point2> polygon;
  double min_x = 0.0, max_x = 0.0, min_y = 0.0, max_y = 0.0;  // bounding box
};

double Cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain: the convex hull, counter-clockwise, without collinear points.
std::vector<Point2> ConvexHull(std::vector<Point2> p) {
  std::sort(p.begin(), p.end(), [](const Point2& a, const Point2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  if (p.size() < 3) return p;
  std::vector<Point2> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], p[i]) <= 0.0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && Cross(hull[k - 2], hull[k - 1], p[i]) <= 0.0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  return hull;
}

// The floor projection of (convex hull of `vertices`) cut by the slab z in [z0, z1]: the hull of
// the vertices inside the slab and of the slab planes' crossings of every segment between two
// vertices (every vertex of the cut polytope is one of these, and all of them lie in it).
std::vector<Point2> SlabCut(const std::vector<mjtNum>& vertices, double z0, double z1,
                            bool all_pairs, const std::vector<std::pair<int, int>>& edges) {
  std::vector<Point2> points;
  const int n = static_cast<int>(vertices.size() / 3);
  for (int i = 0; i < n; ++i) {
    const mjtNum* v = &vertices[3 * i];
    if (v[2] >= z0 && v[2] <= z1) points.push_back({v[0], v[1]});
  }
  auto cross_planes = [&](int i, int j) {
    const mjtNum *a = &vertices[3 * i], *b = &vertices[3 * j];
    for (double z : {z0, z1}) {
      if ((a[2] - z) * (b[2] - z) < 0.0) {
        const double t = (z - a[2]) / (b[2] - a[2]);
        points.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])});
      }
    }
  };
  if (all_pairs) {
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) cross_planes(i, j);
    }
  } else {
    for (const auto& e : edges) cross_planes(e.first, e.second);
  }
  return ConvexHull(points);
}

// Vertices in world coordinates of local points (x, y, z) of a geom at `pos` with rotation `mat`.
void AddWorldPoint(const mjtNum* pos, const mjtNum* mat, double x, double y, double z,
                   std::vector<mjtNum>* out) {
  for (int r = 0; r < 3; ++r) {
    out->push_back(pos[r] + mat[3 * r] * x + mat[3 * r + 1] * y + mat[3 * r + 2] * z);
  }
}

// A polyhedron circumscribing the ellipsoid with semi-axes (a, b, c): a latitude-longitude grid
// scaled out by 1 / cos(pi / segments) per angular direction.
void AddEllipsoid(const mjtNum* pos, const mjtNum* mat, double a, double b, double c,
                  double centre_z, int segments, std::vector<mjtNum>* out) {
  const double grow = 1.0 / (std::cos(M_PI / segments) * std::cos(M_PI / segments));
  const int rings = segments / 2;
  for (int i = 0; i <= rings; ++i) {
    const double phi = -M_PI / 2 + M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double theta = 2.0 * M_PI * j / segments;
      AddWorldPoint(pos, mat, grow * a * std::cos(phi) * std::cos(theta),
                    grow * b * std::cos(phi) * std::sin(theta), centre_z + grow * c * std::sin(phi),
                    out);
    }
  }
}

// Radius of the floor projection of the slab cut of a vertical round shape whose cross-section has
// radius `r` over the z range [lo, hi] of its axis segment and shrinks as a circle of radius `cap`
// beyond it (cap = r for capsules and spheres, 0 for cylinders' flat ends). Negative: no cut.
double VerticalCutRadius(double r, double cap, double lo, double hi, double z0, double z1) {
  if (z1 >= lo && z0 <= hi) return r;
  const double gap = z0 > hi ? z0 - hi : lo - z1;  // distance from the band to the segment's end
  if (gap >= cap) return -1.0;
  return std::sqrt(cap * cap - gap * gap);
}

bool MakeFootprint(const mjModel* m, const mjData* d, int g, const GroundTruthGridOptions& o,
                   Footprint* f) {
  const mjtNum* pos = d->geom_xpos + 3 * g;
  const mjtNum* mat = d->geom_xmat + 9 * g;  // row-major: column k is the geom's local axis k
  const mjtNum* size = m->geom_size + 3 * g;
  const double z0 = o.band_min_z, z1 = o.band_max_z;
  const int type = m->geom_type[g];
  const bool vertical = std::abs(mat[8]) > 1.0 - 1e-9;
  const int n = o.round_segments;

  double disc_radius = -2.0;  // -2: not a disc case; -1: a disc case that misses the band
  if (type == mjGEOM_SPHERE) {
    disc_radius = VerticalCutRadius(size[0], size[0], pos[2], pos[2], z0, z1);
  } else if (vertical && type == mjGEOM_CYLINDER) {
    disc_radius = VerticalCutRadius(size[0], 0.0, pos[2] - size[1], pos[2] + size[1], z0, z1);
  } else if (vertical && type == mjGEOM_CAPSULE) {
    disc_radius = VerticalCutRadius(size[0], size[0], pos[2] - size[1], pos[2] + size[1], z0, z1);
  } else if (vertical && type == mjGEOM_ELLIPSOID && size[0] == size[1]) {
    // A spheroid's section at height h from its centre has radius a sqrt(1 - h^2 / c^2).
    const double gap = z0 > pos[2] ? z0 - pos[2] : (z1 < pos[2] ? pos[2] - z1 : 0.0);
    disc_radius = gap < size[2] ? size[0] * std::sqrt(1.0 - gap * gap / (size[2] * size[2])) : -1.0;
  }
  if (disc_radius > -2.0) {
    if (disc_radius <= 0.0) return false;
    f->is_disc = true;
    f->centre = {pos[0], pos[1]};
    f->radius = disc_radius;
    f->min_x = pos[0] - disc_radius;
    f->max_x = pos[0] + disc_radius;
    f->min_y = pos[1] - disc_radius;
    f->max_y = pos[1] + disc_radius;
    return true;
  }

  std::vector<mjtNum> vertices;
  std::vector<std::pair<int, int>> edges;
  bool all_pairs = true;
  if (type == mjGEOM_BOX) {
    for (int i = 0; i < 8; ++i) {
      AddWorldPoint(pos, mat, (i & 1 ? 1 : -1) * size[0], (i & 2 ? 1 : -1) * size[1],
                    (i & 4 ? 1 : -1) * size[2], &vertices);
    }
    for (int i = 0; i < 8; ++i) {
      for (int bit : {1, 2, 4}) {
        if (!(i & bit)) edges.push_back({i, i | bit});
      }
    }
    all_pairs = false;
  } else if (type == mjGEOM_CYLINDER) {
    const double rho = size[0] / std::cos(M_PI / n);  // circumscribed polygon
    for (double z : {-size[1], size[1]}) {
      for (int j = 0; j < n; ++j) {
        const double theta = 2.0 * M_PI * j / n;
        AddWorldPoint(pos, mat, rho * std::cos(theta), rho * std::sin(theta), z, &vertices);
      }
    }
  } else if (type == mjGEOM_CAPSULE) {
    for (double z : {-size[1], size[1]}) {
      AddEllipsoid(pos, mat, size[0], size[0], size[0], z, n, &vertices);
    }
  } else if (type == mjGEOM_ELLIPSOID) {
    AddEllipsoid(pos, mat, size[0], size[1], size[2], 0.0, n, &vertices);
  } else {
    return false;
  }
  f->polygon = SlabCut(vertices, z0, z1, all_pairs, edges);
  if (f->polygon.size() < 3) return false;
  f->min_x = f->max_x = f->polygon[0].x;
  f->min_y = f->max_y = f->polygon[0].y;
  for (const Point2& p : f->polygon) {
    f->min_x = std::min(f->min_x, p.x);
    f->max_x = std::max(f->max_x, p.x);
    f->min_y = std::min(f->min_y, p.y);
    f->max_y = std::max(f->max_y, p.y);
  }
  return true;
}

// Does the footprint cover a positive area of the square [x0, x1] x [y0, y1]?
bool Covers(const Footprint& f, double x0, double x1, double y0, double y1) {
  if (f.is_disc) {
    const double dx = std::max({x0 - f.centre.x, 0.0, f.centre.x - x1});
    const double dy = std::max({y0 - f.centre.y, 0.0, f.centre.y - y1});
    const double reach = f.radius - kMinOverlap;
    return reach > 0.0 && dx * dx + dy * dy < reach * reach;
  }
  // Separating axes of two convex polygons: the square's (x, y, already tested by the caller's
  // bounding box loop up to kMinOverlap) and the polygon's edge normals.
  if (std::min(x1, f.max_x) - std::max(x0, f.min_x) <= kMinOverlap) return false;
  if (std::min(y1, f.max_y) - std::max(y0, f.min_y) <= kMinOverlap) return false;
  const Point2 corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  const std::size_t n = f.polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = f.polygon[i];
    const Point2& b = f.polygon[(i + 1) % n];
    const double nx = b.y - a.y, ny = a.x - b.x;  // outward normal of a counter-clockwise edge
    const double len = std::hypot(nx, ny);
    if (len <= 0.0) continue;
    // The polygon lies at or below a . n along the normal; the square must reach below it by more
    // than kMinOverlap.
    const double edge = (a.x * nx + a.y * ny) / len;
    double square_min = INFINITY;
    for (const Point2& c : corners) square_min = std::min(square_min, (c.x * nx + c.y * ny) / len);
    if (edge - square_min <= kMinOverlap) return false;
  }
  return true;
}

std::string GeomLabel(const mjModel* m, int g) {
  const char* name = mj_id2name(m, mjOBJ_GEOM, g);
  return name ? std::string(name) : "geom #" + std::to_string(g);
}

// The footprints of the geoms of the grid's groups that cut the height band, bodies in
// `excluded` (and their children) left out; meshes and height fields are listed as skipped.
std::vector<Footprint> CollectFootprints(const mjModel* m, const mjData* d,
                                         const GroundTruthGridOptions& o,
                                         const std::set<int>& excluded, GroundTruthGrid* out) {
  std::vector<Footprint> footprints;
  for (int g = 0; g < m->ngeom; ++g) {
    const int type = m->geom_type[g];
    if (type == mjGEOM_PLANE) continue;
    const int group = m->geom_group[g];
    if (group < 0 || group > 5 || !o.groups[group]) continue;
    bool skip = false;
    for (int b = m->geom_bodyid[g]; b > 0 && !skip; b = m->body_parentid[b])
      skip = excluded.count(b);
    if (skip) continue;
    if (type == mjGEOM_MESH || type == mjGEOM_HFIELD) {
      // Within the band by its bounding sphere: worth telling the user the grid lacks it.
      const double z = d->geom_xpos[3 * g + 2], r = m->geom_rbound[g];
      if (z + r >= o.band_min_z && z - r <= o.band_max_z)
        out->skipped_geoms.push_back(GeomLabel(m, g));
      continue;
    }
    Footprint f;
    if (MakeFootprint(m, d, g, o, &f)) footprints.push_back(std::move(f));
  }
  return footprints;
}

// The grid's origin and size: the footprints' bounds plus the margin on multiples of the
// resolution (auto_extent), or the options' fixed extent. An error message, or empty.
std::string PlaceGrid(const std::vector<Footprint>& footprints, const GroundTruthGridOptions& o,
                      slam::ProbabilityGrid* grid) {
  grid->resolution = o.resolution;
  if (!o.auto_extent) {
    if (static_cast<double>(o.width) * o.height > kMaxCells) return "the extent exceeds 10^8 cells";
    grid->origin_x = o.origin_x;
    grid->origin_y = o.origin_y;
    grid->width = o.width;
    grid->height = o.height;
    return {};
  }
  if (footprints.empty()) return "no geom cuts the height band, so there is no extent";
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  for (const Footprint& f : footprints) {
    min_x = std::min(min_x, f.min_x);
    max_x = std::max(max_x, f.max_x);
    min_y = std::min(min_y, f.min_y);
    max_y = std::max(max_y, f.max_y);
  }
  // Cell borders on multiples of the resolution, so grids of one scene line up.
  const double i0 = std::floor((min_x - o.margin_m) / o.resolution);
  const double j0 = std::floor((min_y - o.margin_m) / o.resolution);
  const double i1 = std::ceil((max_x + o.margin_m) / o.resolution);
  const double j1 = std::ceil((max_y + o.margin_m) / o.resolution);
  if ((i1 - i0) * (j1 - j0) > kMaxCells) return "the extent exceeds 10^8 cells";
  grid->origin_x = i0 * o.resolution;
  grid->origin_y = j0 * o.resolution;
  grid->width = static_cast<int>(i1 - i0);
  grid->height = static_cast<int>(j1 - j0);
  return {};
}

// Every cell a footprint covers is occupied (1).
void FillFootprints(const std::vector<Footprint>& footprints, slam::ProbabilityGrid* grid) {
  grid->probability.assign(static_cast<std::size_t>(grid->width) * grid->height, 0.0f);
  const double res = grid->resolution;
  for (const Footprint& f : footprints) {
    const int i_lo = std::max(0, static_cast<int>(std::floor((f.min_x - grid->origin_x) / res)));
    const int i_hi =
        std::min(grid->width - 1, static_cast<int>(std::floor((f.max_x - grid->origin_x) / res)));
    const int j_lo = std::max(0, static_cast<int>(std::floor((f.min_y - grid->origin_y) / res)));
    const int j_hi =
        std::min(grid->height - 1, static_cast<int>(std::floor((f.max_y - grid->origin_y) / res)));
    for (int j = j_lo; j <= j_hi; ++j) {
      const double y0 = grid->origin_y + j * res;
      for (int i = i_lo; i <= i_hi; ++i) {
        float& cell = grid->probability[static_cast<std::size_t>(j) * grid->width + i];
        if (cell == 1.0f) continue;
        const double x0 = grid->origin_x + i * res;
        if (Covers(f, x0, x0 + res, y0, y0 + res)) cell = 1.0f;
      }
    }
  }
}

}  // namespace

bool RasterizeGroundTruthGrid(const mjModel* m, const mjData* d, const GroundTruthGridOptions& o,
                              GroundTruthGrid* out, std::string* error) {
  auto fail = [&](const std::string& message) {
    *error = "ground-truth grid: " + message;
    return false;
  };
  if (!(o.resolution > 0.0)) return fail("resolution must be > 0 m");
  if (!(o.band_min_z < o.band_max_z)) return fail("band_min_z must be below band_max_z");
  if (o.round_segments < 8) return fail("round_segments must be >= 8");
  if (!o.auto_extent && (o.width <= 0 || o.height <= 0)) {
    return fail("a fixed extent needs width and height > 0 cells");
  }
  std::set<int> excluded;
  for (const std::string& name : o.exclude_bodies) {
    const int id = mj_name2id(m, mjOBJ_BODY, name.c_str());
    if (id < 0) return fail("the model has no body named '" + name + "' to exclude");
    excluded.insert(id);
  }
  *out = GroundTruthGrid();
  const std::vector<Footprint> footprints = CollectFootprints(m, d, o, excluded, out);
  out->rasterised_geoms = static_cast<int>(footprints.size());
  if (const std::string why = PlaceGrid(footprints, o, &out->grid); !why.empty()) return fail(why);
  FillFootprints(footprints, &out->grid);
  return true;
}

}  // namespace testbed::sim
