#pragma once
// Every blackboard entry, named once with its type. A stage that puts an entry declares it (Stage::writes),
// a stage that gets one declares it (Stage::reads): the executor orders stages by these edges as it does by
// buffers, and refuses an undeclared get or put.
#include <cstdint>
#include <memory>
#include <vector>

namespace pastel {

struct RegionTable;
struct PencilPair;
struct SortedEdges;

template <class T>
struct BoardKey {
  const char* name;
};

using HostLabels = std::shared_ptr<const std::vector<std::uint32_t>>;

namespace board {
// The segmentation: how many regions, the host copy of each pixel's region (host stages read it: the region
// table, the pencil search), the region table.
inline constexpr BoardKey<std::uint32_t> kRegionCount{"region_count"};
inline constexpr BoardKey<HostLabels> kLabels{"labels"};
inline constexpr BoardKey<HostLabels> kReducedLabels{"segment-labels"};  // of the reduced photo
inline constexpr BoardKey<std::shared_ptr<const RegionTable>> kRegions{"regions"};
// The sorted edges being read back, with the reads' events (union-find waits for those alone).
inline constexpr BoardKey<std::shared_ptr<SortedEdges>> kSortedEdges{"sorted-edges"};
inline constexpr BoardKey<std::uint32_t> kDartCount{"dart_count"};
inline constexpr BoardKey<std::shared_ptr<const std::vector<PencilPair>>> kPencilPairs{"pencil_pairs"};
// The (region, pair, transparency) candidates the colored-pencil search scored on the device.
inline constexpr BoardKey<std::uint64_t> kSearchCandidates{"search_candidates"};
}  // namespace board

}  // namespace pastel
