/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphJunctionMergingFilter_h
#define itkCenterlineGraphJunctionMergingFilter_h

#include "itkCenterlineGraphToCenterlineGraphFilter.h"

namespace itk
{
/** \class CenterlineGraphJunctionMergingFilter
 * \brief Merges near-duplicate junctions of a CenterlineGraph into one.
 *
 * Two junctions (degree >= 3) joined by a branch shorter than
 * MergeDistanceFactor times the larger of their two radii are merged: the
 * branch's inner vertices are removed and the junctions become one vertex, at
 * the mean of the merged junction positions, with the largest radius, the mean
 * accumulation and confidence, and the label of the lowest junction id (which
 * keeps its slot). Every other edge of the merged junctions is kept, moved to
 * the merged vertex; edges that would become self loops or duplicates go.
 * Merging is transitive (a chain of close junctions becomes one vertex), done
 * with a union-find in one pass, and passes repeat until no short branch
 * between junctions remains (each pass removes at least one junction).
 *
 * The default factor 1.0 merges junctions closer than one radius, i.e. both
 * inside the same tube cross-section, which is how a spurious double junction
 * of the geodesic graph looks (METHOD.md, "Fragmentation").
 *
 * \sa CenterlineGraphSpurPruningFilter
 * \ingroup TubeVoteGraph
 */
class CenterlineGraphJunctionMergingFilter : public CenterlineGraphToCenterlineGraphFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphJunctionMergingFilter);

  using Self = CenterlineGraphJunctionMergingFilter;
  using Superclass = CenterlineGraphToCenterlineGraphFilter;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphJunctionMergingFilter, CenterlineGraphToCenterlineGraphFilter);

  /** Junctions joined by a branch shorter than this factor times the larger
   * junction radius merge (dimensionless, >= 0). Default: 1.0. */
  itkSetMacro(MergeDistanceFactor, double);
  itkGetConstMacro(MergeDistanceFactor, double);

  /** Number of junctions removed by merging in the last Update() (a group of k
   * junctions merged into one counts k - 1). */
  itkGetConstMacro(NumberOfMergedJunctions, std::size_t);

protected:
  CenterlineGraphJunctionMergingFilter() = default;
  ~CenterlineGraphJunctionMergingFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  /** One pass; returns the number of junctions removed. */
  std::size_t
  MergeOnce(GraphType * graph) const;

  double      m_MergeDistanceFactor{ 1.0 };
  std::size_t m_NumberOfMergedJunctions{ 0 };
};
} // namespace itk

#endif
