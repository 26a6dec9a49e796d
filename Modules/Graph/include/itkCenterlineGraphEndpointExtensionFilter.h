/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphEndpointExtensionFilter_h
#define itkCenterlineGraphEndpointExtensionFilter_h

#include "itkCenterlineGraphMaskFilter.h"
#include "itkImage.h"

namespace itk
{
/** \class CenterlineGraphEndpointExtensionFilter
 * \brief Follows every free end of a CenterlineGraph to the end of its tube
 * in a mask.
 *
 * The vote stops short of a tube's free end: the rays from its last rings
 * meet no opposite wall, so the confident voxels end up to a radius or more
 * before the end cap (and, on a tapering tube such as a wood knot, several
 * voxels before its tip). With the segmentation at hand, the end can be
 * found: for every endpoint e (degree 1) of radius r and direction d (from
 * the vertex DirectionSampleCount steps back along its branch, or the
 * branch's other end if nearer, to e):
 *  1. a Dijkstra search over the foreground (ForegroundVoxelSearch) from e's
 *     voxel, up to MaximumExtensionFactor * r + 2 h of geodesic length (h the
 *     largest spacing), through the voxels ahead of e ((x - e) . d >= -h);
 *     an end whose search reaches the lumen
 *     (|x - u| <= radius(u)) of a vertex u of another branch faces a gap or
 *     a junction, not the end of its tube, and is left as it is;
 *  2. f: the reached voxel farthest along d (ties: nearest the line e + t d,
 *     then lower index); the tube's tip is half a voxel (h / 2) beyond it,
 *     where the mask's surface lies (at f itself when f is on the mask's
 *     border: a tube cut by the image edge ends there);
 *  3. the end cap's length s behind the tip: the tube's half-width w(t) at t
 *     mm behind the tip along d (the largest distance from the line e + t d
 *     of the reached voxels in that slab of width h, plus h / 2 to the
 *     surface) is at least t over a round end cap (w(t) = sqrt(2 r t - t^2)
 *     >= t for t <= r) and below t on a tip that narrows faster than 45
 *     degrees; s is the largest t, in steps of h/2, with w(t) >= t (0 at the
 *     image's edge);
 *  4. the new end q = tip - s d; when |q - e| >= h, vertices every h (at most)
 *     from e to q are added, with e's radius decreasing linearly to
 *     min(s, r) at q, and e's label; nothing else moves.
 * Run it after the spur pruning (a spur's end is no tube end).
 *
 * Defaults: MaximumExtensionFactor 4 (radii), DirectionSampleCount 3. The
 * ends are independent: they are searched in parallel
 * (MultiThreaderBase::ParallelizeArray) and applied in vertex order, so the
 * result does not depend on the number of threads.
 *
 * \sa CenterlineGraphForegroundBridgingFilter, CenterlineGraphCleanupFilter
 * \ingroup TubeVoteGraph
 */
template <typename TMaskImage = Image<unsigned char, 3>>
class ITK_TEMPLATE_EXPORT CenterlineGraphEndpointExtensionFilter : public CenterlineGraphMaskFilter<TMaskImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphEndpointExtensionFilter);

  using Self = CenterlineGraphEndpointExtensionFilter;
  using Superclass = CenterlineGraphMaskFilter<TMaskImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphEndpointExtensionFilter, CenterlineGraphMaskFilter);

  using MaskImageType = TMaskImage;


  /** Longest search, in end radii (> 0; plus two voxels). Default 4. */
  itkSetMacro(MaximumExtensionFactor, double);
  itkGetConstMacro(MaximumExtensionFactor, double);

  /** Vertices back along the branch for the end's direction (>= 1). Default 3. */
  itkSetMacro(DirectionSampleCount, unsigned int);
  itkGetConstMacro(DirectionSampleCount, unsigned int);

  /** After Update(): ends moved, and their mean move (mm). */
  itkGetConstMacro(NumberOfExtendedEndpoints, std::size_t);
  itkGetConstMacro(MeanExtension, double);

protected:
  CenterlineGraphEndpointExtensionFilter();
  ~CenterlineGraphEndpointExtensionFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;

  void
  GenerateData() override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  double       m_MaximumExtensionFactor{ 4.0 };
  unsigned int m_DirectionSampleCount{ 3 };

  std::size_t m_NumberOfExtendedEndpoints{ 0 };
  double      m_MeanExtension{ 0.0 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkCenterlineGraphEndpointExtensionFilter.hxx"
#endif

#endif
