// Particle trajectories as a tree of shared nodes: a particle holds its newest node, each node
// points at its parent, so resampling copies one pointer and the copies share their common
// ancestry.
#pragma once

#include <memory>
#include <vector>

#include "slam/sensor_data.hpp"

namespace testbed::slam {

struct PathNode {
  PathNode(const StampedPose& p, std::shared_ptr<PathNode> parent_node)
      : pose(p), parent(std::move(parent_node)) {}
  /// Unlinks the chain of ancestors nobody else holds iteratively: a path thousands of poses long
  /// must not recurse that deep in the destructor.
  ~PathNode() {
    std::shared_ptr<PathNode> p = std::move(parent);
    while (p && p.use_count() == 1) {
      std::shared_ptr<PathNode> next = std::move(p->parent);
      p = std::move(next);
    }
  }
  PathNode(const PathNode&) = delete;
  PathNode& operator=(const PathNode&) = delete;

  StampedPose pose;
  std::shared_ptr<PathNode> parent;  ///< nullptr at the first processed scan
};

/// The path ending at `leaf`, oldest first.
inline std::vector<StampedPose> PathToRoot(const PathNode* leaf) {
  std::vector<StampedPose> out;
  for (const PathNode* n = leaf; n != nullptr; n = n->parent.get()) out.push_back(n->pose);
  return {out.rbegin(), out.rend()};
}

}  // namespace testbed::slam
