#pragma once
// Leaf-by-leaf agreement of two occupancy octrees of the same resolution,
// counted on finest-level voxels (a pruned leaf counts for every voxel it
// covers). Used by the map benchmark and tests to hold GlobalMap's fast
// insertion against OcTree::insertPointCloud. Stateless; thread safe for
// const trees.

#include <cstddef>

namespace octomap {
class OcTree;
}

namespace farsight::map {

struct LeafAgreement {
  std::size_t reference_occupied = 0;  // finest voxels the reference holds as occupied
  std::size_t reference_free = 0;
  std::size_t occupied_agree = 0;      // ... that the candidate also holds as occupied
  std::size_t free_agree = 0;          // ... that the candidate also holds as free
  std::size_t candidate_occupied = 0;  // finest voxels the candidate holds as occupied
  std::size_t candidate_free = 0;

  // Fraction of the reference's occupied (free) voxels the candidate agrees
  // on; 1 when the reference has none.
  double occupiedRecall() const;
  double freeRecall() const;
  // Fraction of the candidate's occupied (free) voxels the reference agrees
  // on: low when the candidate marks voxels the reference does not.
  double occupiedPrecision() const;
  double freePrecision() const;
  // The smaller of recall and precision: "in agreement" both ways.
  double occupiedAgreement() const;
  double freeAgreement() const;
};

// Errors are not possible; trees of different resolution agree on nothing
// useful, so callers compare trees of one resolution.
LeafAgreement compareLeaves(const octomap::OcTree& reference, const octomap::OcTree& candidate);

}  // namespace farsight::map
