#pragma once
// Every device buffer the stages use, declared once with its layout: the stage that writes one sizes it from
// its key (`buffers::kLabels.spec(size)`), the stages that read it name it by its key. The graph builders
// choose among keys of one layout where a stage serves several purposes (a LIC of pencil noise into "lic", of
// the bottom strokes' noise into "lic-bottom"). The first part lists the buffers stages hand one another; the
// second those private to one stage (its scratch space), which the executor pools like the others.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"
#include "pipeline/stroke_table.hpp"

namespace pastel {

// A picture-sized buffer: `bytes_per_pixel` for each pixel of each plane.
struct ImageBufferKey {
  const char* name;
  std::size_t bytes_per_pixel;
  View view = View::None;
  BufferSpec spec(ImageSize size, int planes = 1) const {
    return {name, size.pixels() * bytes_per_pixel * static_cast<std::size_t>(planes), view, size.width, size.height,
            planes};
  }
  // Stages take buffer names; a key is its name.
  operator std::string() const { return name; }  // NOLINT(google-explicit-constructor)
  bool operator==(const ImageBufferKey& other) const { return std::string_view(name) == other.name; }
};

// A table of `bytes_per_entry` per entry (per region, per dart, per cell, per sample).
struct TableBufferKey {
  const char* name;
  std::size_t bytes_per_entry;
  BufferSpec spec(std::size_t entries) const { return {name, entries * bytes_per_entry}; }
  operator std::string() const { return name; }  // NOLINT(google-explicit-constructor)
};

// A stage given a key of the graph's choosing checks that it has the layout the stage writes or reads.
inline const ImageBufferKey& with_layout_of(const ImageBufferKey& key, const ImageBufferKey& layout) {
  if (key.bytes_per_pixel != layout.bytes_per_pixel || key.view != layout.view) {
    throw std::logic_error(std::string("buffer '") + key.name + "' has not the layout of '" + layout.name + "'");
  }
  return key;
}

namespace buffers {
// ---- Handed from stage to stage ----
// The photo (load): RGBA float in [0, 1], and its luma.
inline constexpr ImageBufferKey kRgb{"rgb", 4 * sizeof(float), View::Rgba};
inline constexpr ImageBufferKey kLuma{"luma", sizeof(float), View::Gray};
// A photo reduced for the segmentation, or for the automatic strokes' analysis (RGBA float).
inline constexpr ImageBufferKey kSegmentRgb{"segment-rgb", 4 * sizeof(float), View::Rgba};
inline constexpr ImageBufferKey kAnalysisRgb{"analysis-rgb", 4 * sizeof(float), View::Rgba};
// The analysis's features per pixel: Lab, Lab², detail energy, edge, skin, spare.
inline constexpr ImageBufferKey kPixelFeatures{"pixel-features", 8 * sizeof(float)};
// The ETF stage: Sobel gradient (x, y), its normalized magnitude, and the smoothed tangent field.
inline constexpr ImageBufferKey kGradient{"gradient", 2 * sizeof(float), View::Flow};
inline constexpr ImageBufferKey kMagnitude{"magnitude", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kEtf{"etf", 2 * sizeof(float), View::Flow};
// The segmentation: the blurred photo, 4 edges per pixel (quantized weights, ids) and sorted, each pixel's
// region (uint32; "segment-labels" at the reduced size), the region boundaries (one byte), and per region its
// mean colour (RGB, luma) and flow (direction x, y, spread, coherent).
inline constexpr ImageBufferKey kSegmentBlurred{"segment-blurred", 4 * sizeof(float), View::Rgba};
inline constexpr TableBufferKey kEdgeKeys{"edge-keys", sizeof(std::uint32_t)};
inline constexpr TableBufferKey kEdgeIds{"edge-ids", sizeof(std::uint32_t)};
inline constexpr TableBufferKey kSortedKeys{"sorted-keys", sizeof(std::uint32_t)};
inline constexpr TableBufferKey kSortedIds{"sorted-ids", sizeof(std::uint32_t)};
inline constexpr ImageBufferKey kLabels{"labels", sizeof(std::uint32_t), View::Labels};
inline constexpr ImageBufferKey kSegmentLabels{"segment-labels", sizeof(std::uint32_t), View::Labels};
inline constexpr ImageBufferKey kBoundaries{"boundaries", 1, View::Mask};
inline constexpr TableBufferKey kRegionColor{"region-color", 4 * sizeof(float)};
inline constexpr TableBufferKey kRegionFlow{"region-flow", 4 * sizeof(float)};
// The stroke direction per pixel, and colored pencil's top strokes' one.
inline constexpr ImageBufferKey kDirection{"direction", 2 * sizeof(float), View::Flow};
inline constexpr ImageBufferKey kDirectionTop{"direction-top", 2 * sizeof(float), View::Flow};
// The paper's height field.
inline constexpr ImageBufferKey kPaper{"paper", sizeof(float), View::Gray};
// Each pixel's stroke row (one byte), and the rows.
inline constexpr ImageBufferKey kParamLabels{"param-labels", 1, View::Labels};
inline constexpr TableBufferKey kStrokes{"strokes", sizeof(StrokeRow)};
// The darts kept, in order (uint32 ids), each cell's range of them (first, end), and per dart its shape
// (centre, direction), size (length, width, …) and colour with its layer (float4 each).
inline constexpr TableBufferKey kDartIds{"dart-ids", sizeof(std::uint32_t)};
inline constexpr TableBufferKey kCellRanges{"cell-ranges", 2 * sizeof(std::uint32_t)};
inline constexpr TableBufferKey kDartShape{"dart-shape", 4 * sizeof(float)};
inline constexpr TableBufferKey kDartSize{"dart-size", 4 * sizeof(float)};
inline constexpr TableBufferKey kDartColor{"dart-color", 4 * sizeof(float)};
// The pastel layers, premultiplied (d c, d) per plane: the bold noise, then thick-filtered.
inline constexpr ImageBufferKey kNoise{"noise", 4 * sizeof(float), View::Layers};
inline constexpr ImageBufferKey kFiltered{"filtered", 4 * sizeof(float), View::Layers};
// One layer each, where each layer is filtered by a stage of its own (StyleOptions::filter_layers_apart).
inline constexpr ImageBufferKey kFilteredLayers[] = {
    {"filtered-0", 4 * sizeof(float), View::Layers}, {"filtered-1", 4 * sizeof(float), View::Layers},
    {"filtered-2", 4 * sizeof(float), View::Layers}, {"filtered-3", 4 * sizeof(float), View::Layers},
    {"filtered-4", 4 * sizeof(float), View::Layers}, {"filtered-5", 4 * sizeof(float), View::Layers},
    {"filtered-6", 4 * sizeof(float), View::Layers}, {"filtered-7", 4 * sizeof(float), View::Layers}};
// The picture after each pass over it (RGBA); "picture" is the last.
inline constexpr ImageBufferKey kLayeredPicture{"layered-picture", 4 * sizeof(float), View::Rgba};
inline constexpr ImageBufferKey kDetailedPicture{"detailed-picture", 4 * sizeof(float), View::Rgba};
inline constexpr ImageBufferKey kPicture{"picture", 4 * sizeof(float), View::Rgba};
// The detail pass: where it refines, the seeds of its streaks, and the streaks drawn along the flow.
inline constexpr ImageBufferKey kDetailMask{"detail-mask", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kDetailSeeds{"detail-seeds", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kDetailStreaks{"detail-streaks", sizeof(float), View::Gray};
// The flow-based DoG lines: across the flow, then along it.
inline constexpr ImageBufferKey kLinesAcross{"lines-across", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kLinesAlong{"lines-along", sizeof(float), View::Gray};
// The pencil styles: the noise, its LIC (and brought to the photo's tone), the outlines (from the lines,
// from the regions) and the graphite layer (one plane of (d c, d)).
inline constexpr ImageBufferKey kPencilNoise{"pencil-noise", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kLic{"lic", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kLicToned{"lic-toned", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kOutlines{"outlines", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kRegionOutlines{"region-outlines", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kPencilLayer{"pencil-layer", 4 * sizeof(float), View::Layers};
// Colored pencil: per region its pair (bottom, top, transparency, swapped) and the pair's gamut (a gamut
// record: 11 float4, colored_pencil.cl's GAMUT_FLOATS), the two layers' tone, noise and LIC.
inline constexpr TableBufferKey kPencilPairs{"pencil-pairs", 4 * sizeof(float)};
inline constexpr TableBufferKey kPencilGamuts{"pencil-gamuts", 11 * 4 * sizeof(float)};
inline constexpr ImageBufferKey kToneBottom{"tone-bottom", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kToneTop{"tone-top", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kNoiseBottom{"noise-bottom", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kNoiseTop{"noise-top", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kLicBottom{"lic-bottom", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kLicTop{"lic-top", sizeof(float), View::Gray};

// ---- Private to one stage ----
namespace scratch {
// load: the decoded samples as the file had them (bytes).
inline constexpr TableBufferKey kSource{"source", 1};
// etf: the blurred luma and the blur's pass between, each row's largest magnitude (and the whole), the
// tangent field padded by the radius (x, y) and its next iteration, and the padded magnitude decay.
inline constexpr ImageBufferKey kEtfBlurred{"etf-blurred", sizeof(float)};
inline constexpr ImageBufferKey kEtfScratch{"etf-scratch", sizeof(float)};
inline constexpr TableBufferKey kEtfRowMax{"etf-row-max", sizeof(float)};
inline constexpr TableBufferKey kEtfTangent{"etf-tangent", 2 * sizeof(float)};
inline constexpr TableBufferKey kEtfTangentNext{"etf-tangent-next", 2 * sizeof(float)};
inline constexpr TableBufferKey kEtfDecay{"etf-decay", sizeof(float)};
// segment-blur: the pass between the blur's two.
inline constexpr ImageBufferKey kSegmentBlurScratch{"segment-blur-scratch", 4 * sizeof(float)};
// segment-sort: the radix sort's ping-pong keys and ids and its digit histograms.
inline constexpr TableBufferKey kSortScratchKeys{"sort-scratch-keys", sizeof(std::uint32_t)};
inline constexpr TableBufferKey kSortScratchIds{"sort-scratch-ids", sizeof(std::uint32_t)};
inline constexpr TableBufferKey kSortHistogram{"sort-histogram", sizeof(std::uint32_t)};
// paper: the two octaves' lattices of random heights.
inline constexpr TableBufferKey kPaperFineLattice{"paper-fine-lattice", sizeof(float)};
inline constexpr TableBufferKey kPaperCoarseLattice{"paper-coarse-lattice", sizeof(float)};
// darts: the tile's point set (positions, ranks, each cell's first point), which candidates are kept, their
// slots (an exclusive scan of those) and the scan's block totals.
inline constexpr TableBufferKey kDartPositions{"dart-positions", 2 * sizeof(float)};
inline constexpr TableBufferKey kDartRanks{"dart-ranks", sizeof(std::uint32_t)};
inline constexpr TableBufferKey kDartCellFirst{"dart-cell-first", sizeof(std::uint32_t)};
inline constexpr TableBufferKey kDartKeep{"dart-keep", sizeof(std::uint32_t)};
inline constexpr TableBufferKey kDartSlots{"dart-slots", sizeof(std::uint32_t)};
inline constexpr TableBufferKey kDartScanTotals{"dart-scan-totals", sizeof(std::uint32_t)};
// bold-noise: the largest reach of the darts centred in each cell.
inline constexpr TableBufferKey kCellReaches{"cell-reaches", sizeof(float)};
// detail-mask: the picture's difference from the photo, blurred, and the blur's pass between.
inline constexpr ImageBufferKey kDetailDifference{"detail-difference", 4 * sizeof(float)};
inline constexpr ImageBufferKey kDetailBlurred{"detail-blurred", 4 * sizeof(float)};
inline constexpr ImageBufferKey kDetailScratch{"detail-scratch", 4 * sizeof(float)};
// thick-filter: the exact filter's intensity weights; the fast filter's copies of a band's rows (noise planes,
// luma, direction, row), its half-float weighted samples and their cross boxes (per pixel, the planes times
// the levels), each pixel's share of each direction, the angular samples per stroke row and their counts, the
// levels' fit coefficients and the running sums (per pixel, the planes).
inline constexpr TableBufferKey kThickFilterWeights{"thick-filter-weights", sizeof(float)};
inline constexpr ImageBufferKey kBandNoise{"band-noise", 4 * sizeof(float)};
inline constexpr ImageBufferKey kBandLuma{"band-luma", sizeof(float)};
inline constexpr ImageBufferKey kBandDirection{"band-direction", 2 * sizeof(float)};
inline constexpr ImageBufferKey kBandParamLabels{"band-param-labels", 1};
inline constexpr TableBufferKey kOrientedWeighted{"oriented-weighted", sizeof(std::uint16_t)};
inline constexpr TableBufferKey kOrientedBoxed{"oriented-boxed", sizeof(std::uint16_t)};
inline constexpr TableBufferKey kOrientedShares{"oriented-shares", sizeof(std::uint16_t)};
inline constexpr TableBufferKey kOrientedShareMasks{"oriented-share-masks", sizeof(std::uint8_t)};
inline constexpr TableBufferKey kOrientedAngles{"oriented-angles", 2 * sizeof(float)};
inline constexpr TableBufferKey kOrientedAngleCounts{"oriented-angle-counts", sizeof(std::int32_t)};
inline constexpr TableBufferKey kOrientedCoefficients{"oriented-coefficients", sizeof(float)};
inline constexpr TableBufferKey kOrientedSums{"oriented-sums", sizeof(float)};
inline constexpr TableBufferKey kOrientedLineSteps{"oriented-line-steps", 2 * sizeof(std::int32_t)};
// color-search: every pair's gamut (a gamut record per pair and transparency), each region's summarized
// colours (2 float4 each), the candidates it scores and their errors.
inline constexpr TableBufferKey kPencilPairGamuts{"pencil-pair-gamuts", 11 * 4 * sizeof(float)};
inline constexpr TableBufferKey kPencilSamples{"pencil-samples", 2 * 4 * sizeof(float)};
inline constexpr TableBufferKey kPencilCandidates{"pencil-candidates", sizeof(cl_uint2)};
inline constexpr TableBufferKey kPencilErrors{"pencil-errors", sizeof(float)};
// km-composite: per region its pencils' KM primaries or pigments (4 float4).
inline constexpr TableBufferKey kPencilPrimaries{"pencil-primaries", 4 * 4 * sizeof(float)};
inline constexpr TableBufferKey kPencilPigments{"pencil-pigments", 4 * 4 * sizeof(float)};
// pencil-tone: the LIC result and the luma blurred at the reduced size, and the blur's pass between.
inline constexpr ImageBufferKey kToneLicBlurred{"tone-lic-blurred", sizeof(float)};
inline constexpr ImageBufferKey kToneLumaBlurred{"tone-luma-blurred", sizeof(float)};
inline constexpr ImageBufferKey kToneScratch{"tone-scratch", sizeof(float)};
// auto-param-labels: the coarse map (uint32 per reduced pixel), its regions' colours and stroke rows.
inline constexpr TableBufferKey kCoarseLabels{"coarse-labels", sizeof(std::uint32_t)};
inline constexpr TableBufferKey kCoarseColors{"coarse-colors", 4 * sizeof(float)};
inline constexpr TableBufferKey kCoarseRows{"coarse-rows", 1};
}  // namespace scratch
}  // namespace buffers

}  // namespace pastel
