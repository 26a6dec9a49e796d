/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphMaskFilter_h
#define itkCenterlineGraphMaskFilter_h

#include "itkCenterlineGraphToCenterlineGraphFilter.h"
#include "itkImage.h"

namespace itk
{
/** \class CenterlineGraphMaskFilter
 * \brief Base of the graph filters that follow a foreground mask: the mask
 * as input 1 (required; nonzero voxels are the foreground), checked in
 * VerifyPreconditions.
 *
 * Its subclasses: CenterlineGraphForegroundBridgingFilter,
 * CenterlineGraphEndpointExtensionFilter, CenterlineGraphBranchRecoveryFilter
 * and CenterlineGraphForegroundCenteringFilter.
 *
 * \ingroup TubeVoteGraph
 */
template <typename TMaskImage = Image<unsigned char, 3>>
class ITK_TEMPLATE_EXPORT CenterlineGraphMaskFilter : public CenterlineGraphToCenterlineGraphFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphMaskFilter);

  using Self = CenterlineGraphMaskFilter;
  using Superclass = CenterlineGraphToCenterlineGraphFilter;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkTypeMacro(CenterlineGraphMaskFilter, CenterlineGraphToCenterlineGraphFilter);

  using MaskImageType = TMaskImage;
  static_assert(MaskImageType::ImageDimension == 3, "The mask is three-dimensional");

  /** The foreground (nonzero voxels). Required. */
  void
  SetMaskImage(const MaskImageType * mask)
  {
    this->SetNthInput(1, const_cast<MaskImageType *>(mask));
  }
  const MaskImageType *
  GetMaskImage() const
  {
    return static_cast<const MaskImageType *>(this->ProcessObject::GetInput(1));
  }

protected:
  CenterlineGraphMaskFilter() { this->SetNumberOfRequiredInputs(2); }
  ~CenterlineGraphMaskFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override
  {
    Superclass::VerifyPreconditions();
    if (this->GetMaskImage() == nullptr)
    {
      itkExceptionMacro("the foreground mask is not set");
    }
  }
};
} // namespace itk

#endif
