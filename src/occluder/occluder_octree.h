// SPDX-License-Identifier: Apache-2.0
/// @file occluder_octree.h
/// @brief Private: the custom OctoMap tree behind OccluderMap, registered with OctoMap's tree
///        factory as "ObscuraOccluderOcTree" so that AbstractOcTree::read opens occluder.ot.
///
/// Node payload (OccluderVoxelData) is a plain struct written raw by OcTreeDataNode::writeData.
/// Format version 2 (session 7) appends the per-view see-through maxima; version 1 files (48-byte
/// payload) still load, with every see-through maximum 0 ("never seen through": R as before).
/// The tree's writeData prefixes the nodes with a metadata block (magic, model options, view
/// count, frames accumulated) and always writes a root node, because AbstractOcTree::read skips
/// readData for an empty tree. Inner nodes carry an unused payload; the tree is never pruned, so
/// every voxel with evidence is a depth-16 leaf.
#pragma once

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTreeBaseImpl.h>
#include <octomap/OcTreeDataNode.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "obscura/occluder/occluder_map.h"

namespace obscura {

struct OccluderVoxelData {
  int64_t log_odds_q = 0;             // Σ_t evidence, in units of OccluderMap::kLogOddsQuantum
  uint32_t frames_with_evidence = 0;
  uint8_t views_seen = 0;
  uint8_t reserved[3] = {0, 0, 0};
  uint8_t view_reliability_max[OccluderMap::kMaxViews] = {};  // 255 max_t (1 - P_Ĝ) P_Ǧ
  /// 255 max_t (1 - P_Ĝ) P_Ǧ m: the view saw a dynamic object through X (format version 2;
  /// 0 for maps of version 1, which did not store it).
  uint8_t view_see_through_max[OccluderMap::kMaxViews] = {};
  bool operator==(const OccluderVoxelData& rhs) const {
    return std::memcmp(this, &rhs, sizeof(*this)) == 0;
  }
};
static_assert(sizeof(OccluderVoxelData) == 16 + 2 * OccluderMap::kMaxViews, "packed payload");
/// Bytes of a node payload in format version 1 (no see-through maxima): the prefix of the struct.
constexpr size_t kOccluderVoxelDataV1Bytes = 16 + OccluderMap::kMaxViews;

/// The tree node: OctoMap's data node with in-place access to the payload.
class OccluderOcTreeNode : public octomap::OcTreeDataNode<OccluderVoxelData> {
 public:
  OccluderVoxelData& data() { return value; }
  const OccluderVoxelData& data() const { return value; }
  /// Child `i`, created if absent, exactly as OcTreeBaseImpl::createNodeChild does (same child
  /// array allocation, freed by the tree's deleteNodeRecurs) but without touching the tree's
  /// counters: safe when no other thread touches this node. *created counts new nodes.
  OccluderOcTreeNode* TouchChildUnsynchronized(unsigned i, long* created) {
    if (children == nullptr) {
      children = new octomap::AbstractOcTreeNode*[8];
      for (unsigned c = 0; c < 8; ++c) children[c] = nullptr;
    }
    if (children[i] == nullptr) {
      children[i] = new OccluderOcTreeNode();
      ++*created;
    }
    return static_cast<OccluderOcTreeNode*>(children[i]);
  }
};

/// Tree-level state written before the nodes.
struct OccluderTreeMetadata {
  OccluderMapOptions options;
  int32_t num_views = 0;
  std::vector<int32_t> frames;
  OccluderMapProvenance provenance;  // format version 3
};

class OccluderOcTree : public octomap::OcTreeBaseImpl<OccluderOcTreeNode, octomap::AbstractOcTree> {
 public:
  static constexpr const char* kTreeType = "ObscuraOccluderOcTree";
  explicit OccluderOcTree(double resolution_m);

  OccluderOcTree* create() const override { return new OccluderOcTree(resolution); }
  std::string getTreeType() const override { return kTreeType; }
  std::istream& readData(std::istream& s) override;
  std::ostream& writeData(std::ostream& s) const override;

  /// The leaf for `key`, created (with its path) if absent. Reuses the path of the previous call.
  OccluderOcTreeNode* TouchLeaf(const octomap::OcTreeKey& key);
  /// The node at `depth` on the path of `key`, created (with its path, counted) if absent.
  /// Not thread-safe; does not use or change the TouchLeaf path cache.
  OccluderOcTreeNode* TouchNode(const octomap::OcTreeKey& key, unsigned depth);
  /// The leaf of `key` below `node` (the node at `depth` on the key's path), created if absent
  /// with TouchChildUnsynchronized: threads may work under disjoint nodes at once. The caller adds
  /// *created to the tree's size afterwards (AddCreatedNodes).
  OccluderOcTreeNode* TouchLeafBelow(OccluderOcTreeNode* node, unsigned depth,
                                     const octomap::OcTreeKey& key, long* created) const {
    for (unsigned d = depth; d < tree_depth; ++d)
      node = node->TouchChildUnsynchronized(
          octomap::computeChildIdx(key, static_cast<int>(tree_depth - 1 - d)), created);
    return node;
  }
  /// Accounts for nodes created by TouchLeafBelow.
  void AddCreatedNodes(long created) {
    if (created == 0) return;
    tree_size += static_cast<size_t>(created);
    size_changed = true;
  }
  /// Ensures a root exists (so that the written file always carries the metadata).
  void EnsureRoot();
  /// Iterates depth-16 leaves with their keys.
  template <typename Fn>
  void ForEachLeaf(Fn&& fn) const {
    if (root) ForEachLeafRecurs(root, 0, octomap::OcTreeKey(0, 0, 0), fn);
  }

  OccluderTreeMetadata metadata;
  std::string read_error;  // non-empty when readData failed

  /// Registers the tree type with OctoMap's factory (idempotent).
  static void EnsureRegistered();

 private:
  template <typename Fn>
  void ForEachLeafRecurs(const OccluderOcTreeNode* node, unsigned depth,
                         const octomap::OcTreeKey& key, Fn& fn) const {
    if (depth == tree_depth) {
      fn(key, node->getValue());
      return;
    }
    const unsigned bit = tree_depth - 1 - depth;  // child position = key bits at this level
    for (unsigned i = 0; i < 8; ++i) {
      if (!nodeChildExists(node, i)) continue;
      octomap::OcTreeKey child_key = key;
      for (unsigned a = 0; a < 3; ++a)
        child_key[a] = static_cast<octomap::key_type>(child_key[a] | (((i >> a) & 1u) << bit));
      ForEachLeafRecurs(getNodeChild(node, i), depth + 1, child_key, fn);
    }
  }
  bool ReadNodes(OccluderOcTreeNode* node, unsigned depth, size_t payload_bytes, std::istream& s);

  octomap::OcTreeKey last_key_;
  OccluderOcTreeNode* path_[17] = {};
  bool path_valid_ = false;
};

}  // namespace obscura
