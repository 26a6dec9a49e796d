/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphCleanupFilter_h
#define itkCenterlineGraphCleanupFilter_h

#include "itkCenterlineGraphComponentFilter.h"
#include "itkCenterlineGraphGapBridgingFilter.h"
#include "itkCenterlineGraphJunctionMergingFilter.h"
#include "itkCenterlineGraphSmoothingFilter.h"
#include "itkCenterlineGraphSpurPruningFilter.h"

namespace itk
{
/** \class CenterlineGraphCleanupFilter
 * \brief The default clean-up of a raw geodesic graph, as one filter.
 *
 * A mini-pipeline of the single-step filters, each optional:
 *  1. spur pruning (PruneSpurs, on; SpurLengthFactor 2 radii),
 *  2. junction merging (MergeJunctions, on; MergeDistanceFactor 1 radius),
 *  3. gap bridging (BridgeGaps, on; MaximumGapFactor 4 radii, MaximumAngle
 *     45 degrees), followed by a second spur pruning, since a bridge can turn
 *     a fragment end into a spur,
 *  4. dropping components shorter than MinimumComponentLength (mm, default 0:
 *     keep all),
 *  5. smoothing of vertex positions along branches, junctions and endpoints
 *     fixed (Smooth, on; 3 iterations of relaxation 0.5).
 * The defaults of each step are those of its own filter; see them for the
 * rules. Reports what each step changed.
 *
 * \sa CenterlineGraphSpurPruningFilter, CenterlineGraphJunctionMergingFilter,
 *     CenterlineGraphGapBridgingFilter, CenterlineGraphComponentFilter,
 *     CenterlineGraphSmoothingFilter
 * \ingroup TubeVoteGraph
 */
class CenterlineGraphCleanupFilter : public CenterlineGraphToCenterlineGraphFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphCleanupFilter);

  using Self = CenterlineGraphCleanupFilter;
  using Superclass = CenterlineGraphToCenterlineGraphFilter;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphCleanupFilter, CenterlineGraphToCenterlineGraphFilter);

  itkSetMacro(PruneSpurs, bool);
  itkGetConstMacro(PruneSpurs, bool);
  itkBooleanMacro(PruneSpurs);
  itkSetMacro(MergeJunctions, bool);
  itkGetConstMacro(MergeJunctions, bool);
  itkBooleanMacro(MergeJunctions);
  itkSetMacro(BridgeGaps, bool);
  itkGetConstMacro(BridgeGaps, bool);
  itkBooleanMacro(BridgeGaps);
  itkSetMacro(Smooth, bool);
  itkGetConstMacro(Smooth, bool);
  itkBooleanMacro(Smooth);

  /** Spur length limit, in junction radii. Default 2. */
  itkSetMacro(SpurLengthFactor, double);
  itkGetConstMacro(SpurLengthFactor, double);
  /** Spur length floor, mm (CenterlineGraphSpurPruningFilter). Default 0. */
  itkSetMacro(MinimumSpurLength, double);
  itkGetConstMacro(MinimumSpurLength, double);
  /** Junction merge distance, in radii. Default 1. */
  itkSetMacro(MergeDistanceFactor, double);
  itkGetConstMacro(MergeDistanceFactor, double);
  /** Largest bridged gap, in endpoint radii. Default 4. */
  itkSetMacro(MaximumGapFactor, double);
  itkGetConstMacro(MaximumGapFactor, double);
  /** Largest angle between an endpoint's direction and its bridge, degrees.
   * Default 45. */
  itkSetMacro(MaximumGapAngle, double);
  itkGetConstMacro(MaximumGapAngle, double);

  using MaskImageType = CenterlineGraphGapBridgingFilter::MaskImageType;
  /** Optional: the segmentation, for the gap bridging
   * (CenterlineGraphGapBridgingFilter::SetForegroundMask): no bridge crosses
   * more than about two voxels of its background. */
  void
  SetForegroundMask(const MaskImageType * mask)
  {
    this->SetNthInput(1, const_cast<MaskImageType *>(mask));
  }
  const MaskImageType *
  GetForegroundMask() const
  {
    return static_cast<const MaskImageType *>(this->ProcessObject::GetInput(1));
  }
  /** Components shorter than this are dropped, mm. Default 0 (keep all). */
  itkSetMacro(MinimumComponentLength, double);
  itkGetConstMacro(MinimumComponentLength, double);
  /** Smoothing iterations. Default 3. */
  itkSetMacro(SmoothingIterations, unsigned int);
  itkGetConstMacro(SmoothingIterations, unsigned int);

  /** After Update(). */
  itkGetConstMacro(NumberOfPrunedBranches, std::size_t);
  itkGetConstMacro(NumberOfMergedJunctions, std::size_t);
  itkGetConstMacro(NumberOfBridges, std::size_t);
  itkGetConstMacro(NumberOfDroppedComponents, std::size_t);

protected:
  CenterlineGraphCleanupFilter() = default;
  ~CenterlineGraphCleanupFilter() override = default;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  bool         m_PruneSpurs{ true };
  bool         m_MergeJunctions{ true };
  bool         m_BridgeGaps{ true };
  bool         m_Smooth{ true };
  double       m_SpurLengthFactor{ 2.0 };
  double       m_MinimumSpurLength{ 0.0 };
  double       m_MergeDistanceFactor{ 1.0 };
  double       m_MaximumGapFactor{ 4.0 };
  double       m_MaximumGapAngle{ 45.0 };
  double       m_MinimumComponentLength{ 0.0 };
  unsigned int m_SmoothingIterations{ 3 };

  std::size_t m_NumberOfPrunedBranches{ 0 };
  std::size_t m_NumberOfMergedJunctions{ 0 };
  std::size_t m_NumberOfBridges{ 0 };
  std::size_t m_NumberOfDroppedComponents{ 0 };
};
} // namespace itk

#endif
