/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphComponentFilter_h
#define itkCenterlineGraphComponentFilter_h

#include "itkCenterlineGraphToCenterlineGraphFilter.h"

namespace itk
{
/** \class CenterlineGraphComponentFilter
 * \brief Drops the connected components of a CenterlineGraph whose total edge
 * length is below MinimumLength.
 *
 * Meant to run after gap bridging, to remove the small fragments that could not
 * be joined to anything. The vertices of dropped components are removed; the
 * others keep their order (ids are renumbered densely). An isolated vertex is a
 * component of length 0, so any MinimumLength > 0 drops it. With the default 0
 * nothing is dropped.
 *
 * \sa CenterlineGraphGapBridgingFilter, CenterlineGraph::GetConnectedComponents
 * \ingroup TubeVoteGraph
 */
class CenterlineGraphComponentFilter : public CenterlineGraphToCenterlineGraphFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphComponentFilter);

  using Self = CenterlineGraphComponentFilter;
  using Superclass = CenterlineGraphToCenterlineGraphFilter;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphComponentFilter, CenterlineGraphToCenterlineGraphFilter);

  /** Components shorter than this total length (mm, >= 0) are dropped.
   * Default: 0 (keep all). */
  itkSetMacro(MinimumLength, double);
  itkGetConstMacro(MinimumLength, double);

  /** Number of components dropped by the last Update(). */
  itkGetConstMacro(NumberOfDroppedComponents, std::size_t);

protected:
  CenterlineGraphComponentFilter() = default;
  ~CenterlineGraphComponentFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  double      m_MinimumLength{ 0.0 };
  std::size_t m_NumberOfDroppedComponents{ 0 };
};
} // namespace itk

#endif
