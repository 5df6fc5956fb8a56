#pragma once
#include <cstdint>
#include <string>

#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"

namespace pastel {

// The detail pass (kernels/detail.cl): where to refine and the strokes' seeds, then the strokes laid over
// the picture so far (`source`). Between them, a LicStage turns "detail-seeds" into "detail-streaks" along the field.
struct DetailOptions {
  float strength = 0.0f;    // --detail: 0 (off) to 1 (the photo's colour wherever the picture differs)
  float threshold = 0.08f;  // RGB distance of the blurred pictures where refinement starts (full at twice)
  float blur_sigma = 2.0f;  // the stroke scale at the reference size, times the stroke scale
  float seed_share = 0.3f;  // chance a pixel seeds a streak
  int streak_steps = 5;     // LIC steps each way: strokes about 11 pixels long at the reference size
  bool monochrome = false;  // lay the photo's luminance (charcoal)
};

// The streaks' spread: one standard deviation of the mean of 2 steps + 1 seeds.
float detail_spread(const DetailOptions& options);

class DetailMaskStage : public Stage {
 public:
  // `source`: a picture so far (RGBA).
  DetailMaskStage(ImageSize size, DetailOptions options, std::uint32_t seed, const ImageBufferKey& source)
      : Stage("detail-mask", {source, buffers::kRgb, buffers::kMagnitude},
              {buffers::kDetailMask, buffers::kDetailSeeds, buffers::scratch::kDetailDifference,
               buffers::scratch::kDetailBlurred, buffers::scratch::kDetailScratch}),
        size_(size),
        options_(options),
        seed_(seed),
        source_(with_layout_of(source, buffers::kPicture)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  DetailOptions options_;
  std::uint32_t seed_;
  ImageBufferKey source_;
};

class DetailCompositeStage : public Stage {
 public:
  DetailCompositeStage(ImageSize size, DetailOptions options, float grain, const ImageBufferKey& source,
                       const ImageBufferKey& target)
      : Stage("detail-composite",
              {source, buffers::kRgb, buffers::kDetailMask, buffers::kDetailStreaks, buffers::kPaper}, {target}),
        size_(size),
        options_(options),
        grain_(grain),
        source_(with_layout_of(source, buffers::kPicture)),
        target_(with_layout_of(target, buffers::kPicture)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  DetailOptions options_;
  float grain_;
  ImageBufferKey source_, target_;
};

}  // namespace pastel
