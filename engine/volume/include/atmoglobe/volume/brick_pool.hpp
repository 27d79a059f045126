#pragma once
/** @file
 * The GPU side of a bricked volume (volume/bricks.hpp): one pool texture of a fixed number of
 * brick slots, set from the memory budget whatever the grid, the page atlases of the steps
 * shown, and the skipping table over the file's grid from the bricks shown.
 *
 * The pool is slotsX × slotsY bricks of kPagePoints² × nz texels (R32F or R16F; R8 is not
 * paged: its normalisation needs the whole step's range); a second R8 texture of the same
 * shape holds the validity, made when the first brick with a missing value arrives. A brick
 * stays in its slot until a brick the shown pages do not need takes it (least recently shown
 * first).
 */
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/volume/bricks.hpp"
#include "atmoglobe/volume/isosurface.hpp"
#include "atmoglobe/volume/page_refinement.hpp"
#include "atmoglobe/volume/transfer_function.hpp"
#include "atmoglobe/volume/volume_sampler.hpp"

namespace atmo::volume {

/** @brief The share of a command's memory budget its brick pool may take: the rest holds the
 * process (the window with its globe, GL, a coarse level held whole, the bricks being read and
 * prepared: about 750 MB beside the pool, measured flying over a 2000 × 2000 storm on
 * llvmpipe; docs/BENCHMARKS.md, "Session 26"). */
inline constexpr double kPoolShare = 0.4;

class BrickPool final : public VolumeSampler {
 public:
  /** @brief The slots a budget of @p budgetBytes holds (at most kMostSlotsPerSide²; 0 where
   * not even one brick fits), the validity texture's byte a texel counted. */
  static std::size_t slotsFor(const PageLayout& layout, TextureFormat format,
                              std::size_t budgetBytes);
  /** @brief The slots a command's pool has of its memory budget @p commandBudgetBytes: its
   * kPoolShare of it. */
  static std::size_t slotsOfBudget(const PageLayout& layout, TextureFormat format,
                                   std::size_t commandBudgetBytes) {
    return slotsFor(layout, format, std::size_t(double(commandBudgetBytes) * kPoolShare));
  }
  /** @brief A pool of @p slots bricks of @p layout's grid; fails for R8, for no slots or for a
   * grid over kMostPageLevels levels' worth of columns. */
  static Result<std::unique_ptr<BrickPool>> create(const PageLayout& layout, TextureFormat format,
                                                   std::size_t slots);

  const PageLayout& layout() const { return layout_; }
  std::size_t slots() const { return slots_; }
  /**
   * @brief Makes room for @p slots bricks in all (at most kMostSlotsPerSide²; fewer than now:
   * nothing): new textures, the resident bricks copied over on the GPU at their slots (slot
   * numbers, page tables and skipping stay as they are). While it copies, the old and the new
   * textures are both held: the window grows its pool once, from the first frame's few bricks
   * to the budget's (on llvmpipe a texture is cleared when made: a second for 490 MB, which
   * the first frame need not wait for).
   */
  Status grow(std::size_t slots);
  /** @brief Bricks uploaded since the pool was made. */
  std::size_t uploads() const { return uploads_; }
  /** @brief A new frame's needs begin: what the last frame needed may now be taken. */
  void beginFrame() { ++tick_; }
  /**
   * @brief Marks the bricks of @p keys (with @p step) that are resident as needed this frame,
   * so that put() does not take their slots; returns those that are not.
   */
  std::vector<BrickKey> need(const std::vector<BrickKey>& keys, std::uint32_t step);
  /** @brief need() of @p choice's bricks for each of the steps @p shown. */
  std::vector<BrickKey> need(const PageChoice& choice, const ShownSteps& shown);
  /** @brief Uploads @p brick into a free slot, or the least recently needed one not needed
   * this frame (it is then needed); fails where every slot is. */
  Status put(Brick brick);
  bool holds(const BrickKey& key) const { return slotOf_.count(key) != 0; }
  /**
   * @brief Shows @p current of step @p step (and @p next of @p nextStep blended by @p fraction
   * where given): their page atlases are uploaded. Bricks they name that are not resident fall
   * back to coarser ones.
   */
  void show(const PageChoice& current, std::uint32_t step, const PageChoice* next = nullptr,
            std::uint32_t nextStep = 0, double fraction = 0.0);
  /** @brief Rebuilds the skipping table and visible box from the bricks shown, as
   * VolumeTexture::updateSkipping does from whole steps. */
  void updateSkipping(const TransferFunction& tf, const IsoSettings& iso = {});
  /** @brief The function (and surfaces) the slots' detail is for; updateSkipping() sets it
   * too. */
  void setDetail(TransferDetail detail);
  /** @brief A resident brick's subBlockDetail() under the function set (refinePages reads
   * it); null where the brick is not resident. */
  const float* detailOf(const BrickKey& key) const;
  /** @brief A resident brick's subBlockBits() for the ranges shown; null where not resident. */
  const std::uint32_t* bitsOf(const BrickKey& key) const {
    const auto it = slotOf_.find(key);
    return it == slotOf_.end() ? nullptr : slot_[it->second].bits.data();
  }
  /** @brief The skipping masks over the file's grid (pagedLayerMasks' layout, the steps shown
   * ORed) and the jump table made from them (nearestVisibleLayers'), as the last
   * updateSkipping() left them: tests check them against the whole remade. */
  const std::vector<std::uint32_t>& masks() const { return masks_; }
  const std::vector<std::uint16_t>& nearestTexels() const { return nearest_; }
  /** @brief Mask columns the last updateSkipping() made again (all of them the first time). */
  std::size_t masksUpdated() const { return masksUpdated_; }
  /** @brief Bytes of the textures held. */
  std::size_t bytes() const;
  /** @brief Bytes held in memory for the resident bricks (their skipping ranges and bits, a
   * few KB a brick; their values are only the pool's). */
  std::size_t hostBytes() const;

  void bind() const override;
  const gl::Texture& nearestVisible() const override { return nearestVisible_; }
  const IndexBox& visibleBox() const override { return visibleBox_; }
  TextureFormat format() const override { return format_; }
  double normalizedMin() const override { return 0.0; }
  double normalizedMax() const override { return 1.0; }
  double fraction() const override { return fraction_; }
  bool empty() const override { return !shown_; }
  std::array<glm::vec4, 2> validityBox(int which) const override;
  bool paged() const override { return true; }
  void fillPaging(VolumeBlockData& block) const override;

 private:
  BrickPool() = default;
  struct Slot {
    std::optional<BrickKey> key;
    std::uint64_t version = 0;  // a new brick or new bits: the masks over it are made again
    std::uint64_t needed = 0;  // the need() it was last needed by
    Brick ranges;  // the brick's key and skipping ranges (its values are the pool's)
    std::vector<std::uint32_t> bits;  // subBlockBits() for shownRanges_
    std::vector<float> detail;        // subBlockDetail() for detail_
  };
  PageLayout layout_;
  TextureFormat format_ = TextureFormat::R32F;
  std::size_t slots_ = 0, slotsX_ = 0, slotsY_ = 0, uploads_ = 0;
  gl::Texture pool_, validity_;
  gl::Texture pages_[2];
  std::vector<Slot> slot_;
  std::map<BrickKey, std::size_t> slotOf_;
  std::uint64_t tick_ = 0;
  // What is shown: the choices and their steps.
  bool shown_ = false;
  PageChoice choice_[2];
  std::uint32_t step_[2] = {0, 0};
  bool hasNext_ = false;
  double fraction_ = 0.0;
  std::vector<ValueRange> shownRanges_;  // what the slots' bits are for (updateSkipping)
  TransferDetail detail_;                // what the slots' detail is for
  gl::Texture nearestVisible_;
  // The skipping table is made again only over the level-0 bricks' columns whose inputs
  // changed (updateMasks): per step shown, its own bits (before dilation) and per level-0
  // brick a signature of what they were made from (the level chosen, the slots and versions
  // of the bricks read there).
  struct StepMasks {
    std::vector<std::uint32_t> own;
    std::vector<std::uint64_t> signature;
  };
  StepMasks stepMasks_[2];
  std::vector<std::uint32_t> own_;    // the steps' own bits ORed
  std::uint64_t versions_ = 0;
  std::size_t masksUpdated_ = 0;      // columns made again by the last updateMasks()
  void updateMasks();
  // updateMasks' parts: a level-0 brick's mask columns; each level's slots of a step; a step's
  // own bits remade where its signatures changed (those bricks marked in @p dirty); the masks,
  // jump table and box remade over the dirty bricks' rows.
  ColumnRect columnsOf(std::size_t fb) const;
  std::vector<std::vector<std::int64_t>> slotTable(std::uint32_t step) const;
  bool updateStepMasks(int s, std::vector<char>& dirty);
  void remakeMasks(const std::vector<char>& dirty);
  std::uint64_t regionSignature(int s, std::size_t fb, const std::vector<std::vector<std::int64_t>>& slots) const;
  std::vector<std::uint32_t> masks_;  // what nearestVisible_ was made from
  std::vector<std::uint16_t> nearest_;  // its texels (kept: 25 MB for a 2000 × 2000 grid)
  IndexBox visibleBox_;
};

/**
 * @brief Reads @p keys (bricks not resident: BrickPool::need) from @p source on the task pool,
 * a batch at a time so that at most a batch is held in memory, and puts them into @p pool;
 * @p progress (optional) is told after each batch. Fails on the first brick that cannot be read.
 */
Status loadBricks(BrickPool& pool, const BrickSource& source, const std::vector<BrickKey>& keys,
                  const std::function<void(std::size_t done, std::size_t total)>& progress = {});

/** @brief What loadRefined() read and drew. */
struct LoadedPages {
  PageChoice choice;        ///< the choice loaded, refined where the bricks showed detail
  std::size_t read = 0;     ///< bricks read
  std::size_t refined = 0;  ///< level-0 bricks drawn finer than the pixel rule chose
  std::size_t heldBack = 0; ///< those with detail left coarser for want of slots
};

/**
 * @brief Reads what @p choice (choosePages' for @p need) needs of the steps @p shown into
 * @p pool, then refines it where the bricks read show the transfer function's detail (@p tf
 * with @p iso: refinePages, within @p slotsPerStep a step) and reads again, until nothing more
 * is refined: a picture that waits for every brick it wants (render, record, bench).
 * @p tf null: the pixel rule alone.
 */
Result<LoadedPages> loadRefined(BrickPool& pool, const BrickSource& source, PageChoice choice,
                                const ShownSteps& shown, const ViewNeed& need,
                                const TransferFunction* tf, const IsoSettings& iso,
                                std::size_t slotsPerStep,
                                const std::function<void(std::size_t done, std::size_t total)>& progress = {});

}  // namespace atmo::volume
