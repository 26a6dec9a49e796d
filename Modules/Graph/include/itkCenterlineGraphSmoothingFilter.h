/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphSmoothingFilter_h
#define itkCenterlineGraphSmoothingFilter_h

#include "itkCenterlineGraphToCenterlineGraphFilter.h"

namespace itk
{
/** \class CenterlineGraphSmoothingFilter
 * \brief Laplacian smoothing of the vertex positions (and radii) along the
 * branches of a CenterlineGraph, with endpoints and junctions fixed.
 *
 * Each iteration moves every vertex of degree 2 towards the midpoint of its two
 * neighbours: p <- p + Relaxation * ((p_prev + p_next) / 2 - p), all vertices
 * at once (Jacobi), so the result does not depend on the vertex order. Nodes
 * (degree != 2) never move, so branch ends stay exactly where they were. With
 * SmoothRadius the radius is smoothed the same way. The topology is unchanged.
 * A closed branch without any node (a ring) has no fixed vertex and slowly
 * shrinks, as a Laplacian flow does.
 *
 * \sa CenterlineGraphSpurPruningFilter
 * \ingroup TubeVoteGraph
 */
class CenterlineGraphSmoothingFilter : public CenterlineGraphToCenterlineGraphFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphSmoothingFilter);

  using Self = CenterlineGraphSmoothingFilter;
  using Superclass = CenterlineGraphToCenterlineGraphFilter;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphSmoothingFilter, CenterlineGraphToCenterlineGraphFilter);

  /** Number of smoothing sweeps (0 copies the input). Default: 3. */
  itkSetMacro(NumberOfIterations, unsigned int);
  itkGetConstMacro(NumberOfIterations, unsigned int);

  /** Step towards the neighbour midpoint, in [0, 1] (dimensionless).
   * Default: 0.5. */
  itkSetMacro(Relaxation, double);
  itkGetConstMacro(Relaxation, double);

  /** Smooth the radius as well as the position. Default: on. */
  itkSetMacro(SmoothRadius, bool);
  itkGetConstMacro(SmoothRadius, bool);
  itkBooleanMacro(SmoothRadius);

protected:
  CenterlineGraphSmoothingFilter() = default;
  ~CenterlineGraphSmoothingFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  unsigned int m_NumberOfIterations{ 3 };
  double       m_Relaxation{ 0.5 };
  bool         m_SmoothRadius{ true };
};
} // namespace itk

#endif
