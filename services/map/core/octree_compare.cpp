#include "services/map/core/octree_compare.hpp"

#include <octomap/OcTree.h>

namespace farsight::map {
namespace {

double ratio(std::size_t num, std::size_t den) { return den == 0 ? 1.0 : static_cast<double>(num) / static_cast<double>(den); }

// Number of finest-level voxels a leaf at `depth` covers.
std::size_t voxelsOf(const octomap::OcTree& tree, unsigned depth) {
  return std::size_t{1} << (3 * (tree.getTreeDepth() - depth));
}

}  // namespace

double LeafAgreement::occupiedRecall() const { return ratio(occupied_agree, reference_occupied); }
double LeafAgreement::freeRecall() const { return ratio(free_agree, reference_free); }
double LeafAgreement::occupiedPrecision() const { return ratio(occupied_agree, candidate_occupied); }
double LeafAgreement::freePrecision() const { return ratio(free_agree, candidate_free); }
double LeafAgreement::occupiedAgreement() const { return std::min(occupiedRecall(), occupiedPrecision()); }
double LeafAgreement::freeAgreement() const { return std::min(freeRecall(), freePrecision()); }

LeafAgreement compareLeaves(const octomap::OcTree& reference, const octomap::OcTree& candidate) {
  LeafAgreement a;
  for (auto it = candidate.begin_leafs(), end = candidate.end_leafs(); it != end; ++it) {
    const std::size_t n = voxelsOf(candidate, it.getDepth());
    (candidate.isNodeOccupied(*it) ? a.candidate_occupied : a.candidate_free) += n;
  }
  const unsigned max_depth = reference.getTreeDepth();
  for (auto it = reference.begin_leafs(), end = reference.end_leafs(); it != end; ++it) {
    const bool occupied = reference.isNodeOccupied(*it);
    (occupied ? a.reference_occupied : a.reference_free) += voxelsOf(reference, it.getDepth());
    // Walk every finest voxel under the leaf (one for an unpruned leaf).
    const octomap::OcTreeKey base = it.getIndexKey();
    const unsigned span = 1u << (max_depth - it.getDepth());
    for (unsigned dx = 0; dx < span; ++dx) {
      for (unsigned dy = 0; dy < span; ++dy) {
        for (unsigned dz = 0; dz < span; ++dz) {
          const octomap::OcTreeKey k(static_cast<octomap::key_type>(base[0] + dx),
                                     static_cast<octomap::key_type>(base[1] + dy),
                                     static_cast<octomap::key_type>(base[2] + dz));
          const octomap::OcTreeNode* node = candidate.search(k);
          if (node != nullptr && candidate.isNodeOccupied(node) == occupied) {
            ++(occupied ? a.occupied_agree : a.free_agree);
          }
        }
      }
    }
  }
  return a;
}

}  // namespace farsight::map
