#include "slam/map_history.hpp"

#include <cassert>

namespace testbed::slam {

void MapHistory::Add(double travel, const TiledGrid& map) {
  assert(maps_.empty() || travel >= maps_.back().travel);
  if (!maps_.empty() && travel - maps_.back().travel < spacing_) return;
  maps_.push_back({travel, map});
}

const TiledGrid* MapHistory::At(double travel) {
  const double limit = travel - lag_;
  // Keep the newest map old enough, and the newer ones that will be later; drop the rest.
  while (maps_.size() >= 2 && maps_[1].travel <= limit) maps_.pop_front();
  if (maps_.empty() || maps_.front().travel > limit) return nullptr;
  return &maps_.front().map;
}

}  // namespace testbed::slam
