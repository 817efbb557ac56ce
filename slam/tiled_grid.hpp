// A log-odds occupancy grid (eq. (22)) stored in square tiles shared copy-on-write between
// particles: copying a TiledGrid copies tile pointers, and a write unshares only the tile it lands
// in. The grid grows in any direction. Log-odds are fixed point; a cell never observed holds
// kUnknownQ, below any threshold.
//
// Threads: grids that share tiles may be read, written, copied and destroyed concurrently on
// different threads (the filter updates every particle's own grid in parallel), as with
// std::shared_ptr, provided one grid object is not written while another thread uses that same
// object. The tile reference count carries the synchronisation (TileRef): a grid that finds itself
// the only holder of a tile (an acquire load of 1) writes it in place, after every read of the tile
// made through the other grids that held it (each dropped its reference with a release decrement
// after its last read). No bare fence: ThreadSanitizer sees these atomics.
#pragma once

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace testbed::slam {

constexpr int kTileBits = 5;                       ///< tiles of 2^5 = 32 x 32 cells
constexpr int kTileSize = 1 << kTileBits;          ///< cells along a tile side
constexpr int kTileCells = kTileSize * kTileSize;  ///< cells in a tile
constexpr int kTileMask = kTileSize - 1;

/// floor(v) as an int, for cell coordinates (cheaper than std::floor plus a conversion).
inline int FloorToInt(double v) {
  const int i = static_cast<int>(v);
  return i - (v < i);
}

/// floor(c / kTileSize) for any int c, without relying on the sign behaviour of >>.
inline int TileOf(int c) { return c >= 0 ? (c >> kTileBits) : ~((~c) >> kTileBits); }

/// Index of cell (cx, cy) within its tile (GridTile::cells, row-major).
inline int CellIndex(int cx, int cy) { return (cy & kTileMask) * kTileSize + (cx & kTileMask); }

/// Log-odds are stored in fixed point: l = q / kLogOddsScale, |q| <= kMaxLogOddsQ; kUnknownQ marks
/// a cell never observed. 1/1024 is far below any log-odds step (eq. (24)) and the range is +-15.
constexpr float kLogOddsScale = 1024.0f;
constexpr int kMaxLogOddsQ = 15 * 1024;
constexpr std::int16_t kUnknownQ = std::numeric_limits<std::int16_t>::min();
/// A cell observed but never hit (only free-space updates) stores q - kNeverHitOffsetQ, below any
/// matching threshold: whether a cell is an obstacle is then one comparison (IsObstacle).
constexpr int kNeverHitOffsetQ = 16384;

/// l as fixed point (rounded, clamped to the representable range).
inline int QuantiseLogOdds(double l) {
  const double q = std::round(l * kLogOddsScale);
  return static_cast<int>(q > kMaxLogOddsQ ? kMaxLogOddsQ
                                           : (q < -kMaxLogOddsQ ? -kMaxLogOddsQ : q));
}

/// One cell: log-odds, and (as GMapping keeps) the mean position of the returns that hit it, in
/// 1/256 of the cell from its lower-left corner, so matching is not limited to cell centres.
struct GridCell {
  std::int16_t log_odds = kUnknownQ;  ///< q; q - kNeverHitOffsetQ if never hit; kUnknownQ
  std::uint8_t hit_x = 128;
  std::uint8_t hit_y = 128;
};

/// True when the cell has had a positive (hit) update: stored q >= -kMaxLogOddsQ; a cell never
/// hit stores at most -kNeverHitOffsetQ, and kUnknownQ is lower still.
inline bool WasHit(const GridCell& c) { return c.log_odds > -kNeverHitOffsetQ; }
static_assert(kMaxLogOddsQ < kNeverHitOffsetQ && -kNeverHitOffsetQ - kMaxLogOddsQ > kUnknownQ,
              "the hit, never-hit and unknown ranges of GridCell::log_odds must not overlap");

/// The cell's q, whether hit or not; kUnknownQ if never observed.
inline int LogOddsQ(const GridCell& c) {
  if (c.log_odds == kUnknownQ) return kUnknownQ;
  return WasHit(c) ? c.log_odds : c.log_odds + kNeverHitOffsetQ;
}

/// Whether scan matching treats `c` as an obstacle: hit at least once, and log-odds above
/// `threshold_q` (fixed point, > -kMaxLogOddsQ). A threshold below 0 keeps a wall that beams also
/// crossed more often than they hit it (seen at a grazing angle, where neighbouring beams pass
/// through its cells), as GMapping's hit-ratio test does; for a threshold >= 0 the hit condition is
/// implied.
inline bool IsObstacle(const GridCell& c, int threshold_q) { return c.log_odds > threshold_q; }

/// 32 x 32 cells, row-major (index = local_y * kTileSize + local_x), 5 KB. Larger tiles make the
/// first write after a resampling copy more, smaller ones put more of the matcher's 3 x 3 windows
/// across a tile's edge (the slow path) and more tile changes under a beam. Measured (a lidar
/// replay, 1 thread, paired runs; the trajectory bit-identical): 16 -> 32 cells took aces' CPU
/// time 9.00 -> 7.11 s and intel's 14.4 -> 12.5 s, peak memory 152 -> 155 and 131 -> 140 MiB;
/// 64 took aces a further 6 % lower at 167 MiB.
struct GridTile {
  std::array<GridCell, kTileCells> cells{};
  /// Returns averaged into hit_x / hit_y, saturating at kMaxHitCount (then a moving average).
  std::array<std::uint8_t, kTileCells> hits{};
};
constexpr int kMaxHitCount = 32;

/// A GridTile with its reference count, as TiledGrid allocates it (the tile first, so the tile's
/// address is the block's).
struct SharedTile {
  SharedTile() = default;
  explicit SharedTile(const GridTile& t) : tile(t) {}
  GridTile tile;
  std::atomic<int> refs{1};  ///< TileRefs holding this block
};

/// An intrusive counted reference to a SharedTile (what std::shared_ptr was here, but with the
/// memory orders the copy-on-write protocol needs, visible to ThreadSanitizer):
/// - a copy increments relaxed: it only adds a holder, publishing nothing;
/// - dropping a reference decrements acq_rel: the release orders this holder's reads of the tile
///   before a later in-place write by the last holder (see Unique) and before the deletion; the
///   acquire lets the thread that deletes the block see every other holder's accesses;
/// - Unique() is an acquire load: reading 1 synchronises with every earlier release decrement (a
///   release sequence of RMWs), so the caller may write the tile in place.
class TileRef {
 public:
  TileRef() = default;
  /// Adopts a block whose count is already 1 (a new SharedTile).
  explicit TileRef(SharedTile* adopt) : p_(adopt) {}
  TileRef(const TileRef& o) noexcept : p_(o.p_) {
    if (p_) p_->refs.fetch_add(1, std::memory_order_relaxed);
  }
  TileRef(TileRef&& o) noexcept : p_(std::exchange(o.p_, nullptr)) {}
  TileRef& operator=(const TileRef& o) noexcept {
    if (o.p_) o.p_->refs.fetch_add(1, std::memory_order_relaxed);
    Release();
    p_ = o.p_;
    return *this;
  }
  TileRef& operator=(TileRef&& o) noexcept {
    if (this != &o) {
      Release();
      p_ = std::exchange(o.p_, nullptr);
    }
    return *this;
  }
  ~TileRef() { Release(); }

  explicit operator bool() const { return p_ != nullptr; }
  GridTile* get() const { return p_ ? &p_->tile : nullptr; }
  /// True when this is the only reference (non-null), and every other holder's accesses to the tile
  /// happen before the caller's next ones.
  bool Unique() const { return p_->refs.load(std::memory_order_acquire) == 1; }

 private:
  void Release() noexcept {
    if (p_ && p_->refs.fetch_sub(1, std::memory_order_acq_rel) == 1) delete p_;
  }
  SharedTile* p_ = nullptr;
};

/// Eq. (24) with l_0 = 0 (eq. (25)), fixed point: unobserved starts at 0; clamped to +-clamp_q
/// (<= kMaxLogOddsQ). A positive delta (a return) marks the cell as hit, unless `mark_hit` is
/// false (a return in space the map held as free, slam/free_space_returns.hpp).
inline void UpdateLogOdds(GridCell& c, int delta_q, int clamp_q, bool mark_hit = true) {
  const bool hit = (mark_hit && delta_q > 0) || WasHit(c);
  const int v = (c.log_odds == kUnknownQ ? 0 : LogOddsQ(c)) + delta_q;
  const int q = v > clamp_q ? clamp_q : (v < -clamp_q ? -clamp_q : v);
  c.log_odds = static_cast<std::int16_t>(hit ? q : q - kNeverHitOffsetQ);
}

/// Adds a return at fraction (fx, fy) in [0, 1) of cell `i` to the cell's mean hit position.
inline void AddHit(GridTile& t, int i, double fx, double fy) {
  const int n = t.hits[i] < kMaxHitCount ? t.hits[i] + 1 : kMaxHitCount;
  t.hits[i] = static_cast<std::uint8_t>(n);
  GridCell& c = t.cells[i];
  auto mean = [n](std::uint8_t m, double f) {
    const double v = m + (f * 256.0 - m) / n;  // running mean in 1/256 of the cell
    const long r = std::lround(v);
    return static_cast<std::uint8_t>(r < 0 ? 0 : (r > 255 ? 255 : r));
  };
  c.hit_x = mean(c.hit_x, fx);
  c.hit_y = mean(c.hit_y, fy);
}

class TiledGrid {
 public:
  /// `resolution` in metres per cell; cell (cx, cy) covers [cx, cx + 1) * resolution in world x, y.
  explicit TiledGrid(double resolution)
      : resolution_(resolution), inv_resolution_(1.0 / resolution) {}

  double resolution() const { return resolution_; }
  double inv_resolution() const { return inv_resolution_; }

  /// The tile at tile coordinates (tx, ty), or nullptr when none was allocated (all unknown).
  const GridTile* FindTile(int tx, int ty) const {
    const int ix = tx - tile_x0_, iy = ty - tile_y0_;
    if (ix < 0 || iy < 0 || ix >= tiles_x_ || iy >= tiles_y_) return nullptr;
    return index_[static_cast<std::size_t>(iy) * tiles_x_ + ix].get();
  }

  /// Log-odds of cell (cx, cy); NaN when never observed.
  float Get(int cx, int cy) const {
    const GridTile* t = FindTile(TileOf(cx), TileOf(cy));
    if (!t) return std::numeric_limits<float>::quiet_NaN();
    const int q = LogOddsQ(t->cells[CellIndex(cx, cy)]);
    return q == kUnknownQ ? std::numeric_limits<float>::quiet_NaN() : q / kLogOddsScale;
  }

  /// The tile (tx, ty) for writing: allocated (all NaN) if missing, copied first if another grid
  /// shares it (copy-on-write). Grows the tile index when (tx, ty) lies outside it.
  GridTile* MutableTile(int tx, int ty);

  /// Eq. (24) with l_0 = 0 (eq. (25)): l += delta, clamped to [-clamp, clamp]; an unobserved cell
  /// starts from 0. The slow single-cell path (the scan integrator writes tiles directly).
  void AddLogOdds(int cx, int cy, double delta, double clamp);

  /// A return at the centre of cell (cx, cy): AddLogOdds with the occupied `delta`, and the hit
  /// added to the cell's mean (the slow single-cell path, for hand-made grids).
  void AddReturn(int cx, int cy, double delta, double clamp);

  /// True when this grid and `other` hold the same tile object at (tx, ty) (both allocated).
  bool SharesTileWith(const TiledGrid& other, int tx, int ty) const;

  /// Bounds of the allocated tiles in cells: [min_cx, max_cx) x [min_cy, max_cy); empty if none.
  bool AllocatedCellBounds(int* min_cx, int* min_cy, int* max_cx, int* max_cy) const;

  /// Number of allocated tiles referenced by this grid (shared or not).
  int AllocatedTiles() const;

  /// Calls f(const GridTile*) for every allocated tile (to count tiles shared between grids).
  template <class F>
  void ForEachTile(F&& f) const {
    for (const auto& t : index_) {
      if (t) f(t.get());
    }
  }

 private:
  void Grow(int tx, int ty);

  double resolution_;
  double inv_resolution_;
  int tile_x0_ = 0, tile_y0_ = 0;  ///< tile coordinates of index_[0]
  int tiles_x_ = 0, tiles_y_ = 0;  ///< extent of the index in tiles
  std::vector<TileRef> index_;
};

}  // namespace testbed::slam
