/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvPipelineMonitor.h"

namespace tubevote
{
itkEventMacroDefinition(PipelineStepEvent, itk::AnyEvent);
itkEventMacroDefinition(PipelineStepEndEvent, itk::AnyEvent);
itkEventMacroDefinition(PipelineMapsEvent, itk::AnyEvent);

void
PipelineMonitor::BeginStep(const std::string & name, itk::ProcessObject * filter, double progress)
{
  m_StepName = name;
  m_StepFilter = filter;
  m_Progress = progress;
  this->InvokeEvent(PipelineStepEvent());
}

void
PipelineMonitor::AbortPipeline()
{
  m_Abort = true;
  const std::lock_guard<std::mutex> lock(m_RunningMutex);
  if (m_RunningFilter != nullptr)
  {
    m_RunningFilter->AbortGenerateDataOn();
  }
}

void
PipelineMonitor::SetRunningFilter(itk::ProcessObject * filter)
{
  const std::lock_guard<std::mutex> lock(m_RunningMutex);
  m_RunningFilter = filter;
  if (filter != nullptr && m_Abort.load())
  {
    filter->AbortGenerateDataOn();
  }
}

void
PipelineMonitor::ClearRunningFilter(const itk::ProcessObject * filter)
{
  const std::lock_guard<std::mutex> lock(m_RunningMutex);
  if (m_RunningFilter == filter)
  {
    m_RunningFilter = nullptr;
  }
}

void
PipelineMonitor::EndStep(double progress)
{
  m_Progress = progress;
  this->InvokeEvent(PipelineStepEndEvent());
}

void
PipelineMonitor::SetProgress(double progress)
{
  m_Progress = progress;
  this->InvokeEvent(itk::ProgressEvent());
}

void
PipelineMonitor::SetMaps(const PipelineMaps & maps)
{
  m_Maps = maps;
  this->InvokeEvent(PipelineMapsEvent());
}

void
PipelineMonitor::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "StepName: " << m_StepName << std::endl;
  os << indent << "Progress: " << m_Progress.load() << std::endl;
  os << indent << "AbortPipeline: " << (m_Abort.load() ? "On" : "Off") << std::endl;
}
} // namespace tubevote
