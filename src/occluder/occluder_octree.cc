// SPDX-License-Identifier: Apache-2.0
/// @file occluder_octree.cc
/// @brief The custom OctoMap tree: factory registration, metadata block, cached leaf access.
#include "occluder_octree.h"

#include <mutex>

namespace obscura {
namespace {

constexpr char kMagic[16] = {'O', 'B', 'S', 'C', 'U', 'R', 'A', '-', 'O', 'C', 'C', 'L', 'U', 'D', 'E', 'R'};
/// 1: payload without see-through maxima (sessions <= 6); 2: with them; 3: the provenance block
/// (integrator options, volume, rig fingerprint) after the frame list (written now).
constexpr uint32_t kFormatVersion = 3;
constexpr uint32_t kOldestReadableVersion = 1;

template <typename T>
void WritePod(std::ostream& s, const T& v) {
  s.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
bool ReadPod(std::istream& s, T* v) {
  s.read(reinterpret_cast<char*>(v), sizeof(T));
  return static_cast<bool>(s);
}

}  // namespace

OccluderOcTree::OccluderOcTree(double resolution_m)
    : octomap::OcTreeBaseImpl<OccluderOcTreeNode, octomap::AbstractOcTree>(resolution_m) {}

void OccluderOcTree::EnsureRegistered() {
  static std::once_flag once;
  std::call_once(once, [] { octomap::AbstractOcTree::registerTreeType(new OccluderOcTree(0.1)); });
}

void OccluderOcTree::EnsureRoot() {
  if (!root) {
    root = new OccluderOcTreeNode();
    tree_size = 1;
    size_changed = true;
    path_valid_ = false;
  }
}

OccluderOcTreeNode* OccluderOcTree::TouchLeaf(const octomap::OcTreeKey& key) {
  EnsureRoot();
  unsigned start_depth = 0;
  if (path_valid_) {
    const unsigned diff = static_cast<unsigned>((key[0] ^ last_key_[0]) | (key[1] ^ last_key_[1]) |
                                                (key[2] ^ last_key_[2]));
    if (diff == 0) return path_[tree_depth];
    const unsigned highest_bit = 31u - static_cast<unsigned>(__builtin_clz(diff));
    start_depth = tree_depth - 1 - highest_bit;  // nodes at depth <= start_depth are shared
  }
  path_[0] = root;
  OccluderOcTreeNode* node = path_[start_depth];
  for (unsigned d = start_depth; d < tree_depth; ++d) {
    const unsigned pos = octomap::computeChildIdx(key, static_cast<int>(tree_depth - 1 - d));
    node = nodeChildExists(node, pos) ? getNodeChild(node, pos) : createNodeChild(node, pos);
    path_[d + 1] = node;
  }
  last_key_ = key;
  path_valid_ = true;
  return node;
}

OccluderOcTreeNode* OccluderOcTree::TouchNode(const octomap::OcTreeKey& key, unsigned depth) {
  EnsureRoot();
  OccluderOcTreeNode* node = root;
  for (unsigned d = 0; d < depth && d < tree_depth; ++d) {
    const unsigned pos = octomap::computeChildIdx(key, static_cast<int>(tree_depth - 1 - d));
    node = nodeChildExists(node, pos) ? getNodeChild(node, pos) : createNodeChild(node, pos);
  }
  return node;
}

std::ostream& OccluderOcTree::writeData(std::ostream& s) const {
  s.write(kMagic, sizeof(kMagic));
  WritePod(s, kFormatVersion);
  const OccluderMapOptions& o = metadata.options;
  WritePod(s, o.resolution_m);
  WritePod(s, o.model.p_occluder_prior);
  WritePod(s, o.model.p_detect);
  WritePod(s, o.model.p_false_alarm);
  WritePod(s, o.model.p_correlation);
  WritePod(s, o.model.p_dynamic_given_occluder);
  WritePod(s, metadata.num_views);
  const int32_t max_views = OccluderMap::kMaxViews;
  WritePod(s, max_views);
  const uint64_t num_frames = metadata.frames.size();
  WritePod(s, num_frames);
  if (num_frames)
    s.write(reinterpret_cast<const char*>(metadata.frames.data()),
            static_cast<std::streamsize>(num_frames * sizeof(int32_t)));
  const OccluderMapProvenance& p = metadata.provenance;
  WritePod(s, static_cast<uint8_t>(p.known));
  WritePod(s, p.p_dynamic_min);
  WritePod(s, p.min_views);
  WritePod(s, static_cast<uint8_t>(p.corroborate));
  WritePod(s, p.p_view_miss);
  for (int a = 0; a < 3; ++a) WritePod(s, p.volume_min_m[a]);
  for (int a = 0; a < 3; ++a) WritePod(s, p.volume_max_m[a]);
  WritePod(s, p.rig_fingerprint);
  return OcTreeBaseImpl::writeData(s);
}

std::istream& OccluderOcTree::readData(std::istream& s) {
  read_error.clear();
  char magic[sizeof(kMagic)];
  s.read(magic, sizeof(magic));
  uint32_t version = 0;
  if (!s || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0 || !ReadPod(s, &version)) {
    read_error = "missing Obscura occluder metadata block";
    return s;
  }
  if (version < kOldestReadableVersion || version > kFormatVersion) {
    read_error = "unsupported occluder map format version " + std::to_string(version) +
                 " (this build reads versions " + std::to_string(kOldestReadableVersion) + " ... " +
                 std::to_string(kFormatVersion) + ")";
    return s;
  }
  OccluderMapOptions& o = metadata.options;
  int32_t max_views = 0;
  uint64_t num_frames = 0;
  bool ok = ReadPod(s, &o.resolution_m) && ReadPod(s, &o.model.p_occluder_prior) &&
            ReadPod(s, &o.model.p_detect) && ReadPod(s, &o.model.p_false_alarm) &&
            ReadPod(s, &o.model.p_correlation) && ReadPod(s, &o.model.p_dynamic_given_occluder) &&
            ReadPod(s, &metadata.num_views) && ReadPod(s, &max_views) && ReadPod(s, &num_frames);
  if (!ok || max_views != OccluderMap::kMaxViews || num_frames > (1u << 30)) {
    read_error = "corrupt metadata block";
    return s;
  }
  metadata.frames.resize(num_frames);
  if (num_frames)
    s.read(reinterpret_cast<char*>(metadata.frames.data()),
           static_cast<std::streamsize>(num_frames * sizeof(int32_t)));
  if (!s) {
    read_error = "truncated frame list";
    return s;
  }
  metadata.provenance = OccluderMapProvenance{};
  if (version >= 3) {
    OccluderMapProvenance& p = metadata.provenance;
    uint8_t known = 0, corroborate = 0;
    bool ok3 = ReadPod(s, &known) && ReadPod(s, &p.p_dynamic_min) && ReadPod(s, &p.min_views) &&
               ReadPod(s, &corroborate) && ReadPod(s, &p.p_view_miss);
    for (int a = 0; a < 3 && ok3; ++a) ok3 = ReadPod(s, &p.volume_min_m[a]);
    for (int a = 0; a < 3 && ok3; ++a) ok3 = ReadPod(s, &p.volume_max_m[a]);
    ok3 = ok3 && ReadPod(s, &p.rig_fingerprint);
    if (!ok3 || known > 1 || corroborate > 1) {
      read_error = "truncated or corrupt provenance block";
      return s;
    }
    p.known = known != 0;
    p.corroborate = corroborate != 0;
  }
  if (root) {
    read_error = "reading into a non-empty tree";
    return s;
  }
  root = new OccluderOcTreeNode();
  tree_size = 1;
  const size_t payload_bytes = version == 1 ? kOccluderVoxelDataV1Bytes : sizeof(OccluderVoxelData);
  if (!ReadNodes(root, 0, payload_bytes, s)) {
    if (read_error.empty()) read_error = "truncated or corrupt node data";
    return s;
  }
  tree_size = calcNumNodes();
  size_changed = true;
  path_valid_ = false;
  return s;
}

bool OccluderOcTree::ReadNodes(OccluderOcTreeNode* node, unsigned depth, size_t payload_bytes,
                               std::istream& s) {
  OccluderVoxelData data;  // fields past payload_bytes (older versions) keep their zero default
  s.read(reinterpret_cast<char*>(&data), static_cast<std::streamsize>(payload_bytes));
  if (!s) return false;
  node->setValue(data);
  unsigned char children = 0;
  if (!ReadPod(s, &children)) return false;
  if (children != 0 && depth >= tree_depth) {
    read_error = "node below the maximum tree depth";
    return false;
  }
  for (unsigned i = 0; i < 8; ++i)
    if (children & (1u << i))
      if (!ReadNodes(createNodeChild(node, i), depth + 1, payload_bytes, s)) return false;
  return true;
}

}  // namespace obscura
