/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphToCenterlineGraphFilter_h
#define itkCenterlineGraphToCenterlineGraphFilter_h

#include "itkCenterlineGraph.h"
#include "itkProcessObject.h"

namespace itk
{
/** \class CenterlineGraphToCenterlineGraphFilter
 * \brief Base class of the graph clean-up steps: one CenterlineGraph in, one
 * CenterlineGraph out.
 *
 * Follows ITK's ProcessObject pattern: SetInput() / GetInput() / GetOutput(),
 * and MakeOutput() creates a CenterlineGraph, so that the steps chain in an
 * ordinary pipeline (second->SetInput(first->GetOutput()); second->Update()).
 * A subclass implements GenerateData(), which starts with
 * CopyInputToOutput() and then edits the output; the input is never changed.
 *
 * \sa CenterlineGraphSpurPruningFilter, CenterlineGraphJunctionMergingFilter,
 * CenterlineGraphGapBridgingFilter, CenterlineGraphSmoothingFilter,
 * CenterlineGraphComponentFilter
 * \ingroup TubeVoteGraph
 */
class CenterlineGraphToCenterlineGraphFilter : public ProcessObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphToCenterlineGraphFilter);

  using Self = CenterlineGraphToCenterlineGraphFilter;
  using Superclass = ProcessObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkTypeMacro(CenterlineGraphToCenterlineGraphFilter, ProcessObject);

  using GraphType = CenterlineGraph;
  using VertexIdType = GraphType::VertexIdType;
  using VertexIdList = GraphType::VertexIdList;

  /** The graph to clean up (required). */
  using Superclass::SetInput;
  virtual void
  SetInput(const GraphType * input);
  const GraphType *
  GetInput() const;

  /** The cleaned graph. */
  GraphType *
  GetOutput();
  const GraphType *
  GetOutput() const;

  /** Creates a CenterlineGraph for output idx. */
  using Superclass::MakeOutput;
  DataObjectPointer
  MakeOutput(DataObjectPointerArraySizeType idx) override;

protected:
  CenterlineGraphToCenterlineGraphFilter();
  ~CenterlineGraphToCenterlineGraphFilter() override = default;

  /** Copies the input graph into the output; the first step of GenerateData. */
  void
  CopyInputToOutput();
};
} // namespace itk

#endif
