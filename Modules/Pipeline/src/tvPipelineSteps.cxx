/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvPipelineSteps.h"

#include "itkCommand.h"

#include <algorithm>

namespace tubevote
{
PipelineSteps::PipelineSteps(PipelineMonitor * monitor, std::size_t numberOfSteps)
  : m_Monitor(monitor)
  , m_NumberOfSteps(static_cast<double>(std::max<std::size_t>(1, numberOfSteps)))
{}

double
PipelineSteps::Fraction(double withinStep) const
{
  return std::min(1.0, (static_cast<double>(m_Done) + withinStep) / m_NumberOfSteps);
}

void
PipelineSteps::ThrowIfAborted() const
{
  if (m_Monitor && m_Monitor->GetAbortPipeline())
  {
    itk::ProcessAborted e(__FILE__, __LINE__);
    e.SetDescription("the run was aborted");
    throw e;
  }
}

void
PipelineSteps::Watch(itk::ProcessObject * filter, const std::string & name)
{
  // Announced now, so that an observer can watch the filter before it runs.
  if (m_Monitor)
    m_Monitor->BeginStep(name, filter, Fraction(0.0));
  filter->AddObserver(itk::StartEvent(), [this, filter](const itk::EventObject &) {
    this->ThrowIfAborted();
    m_Start = Clock::now();
    if (m_Monitor)
      m_Monitor->SetRunningFilter(filter);
  });
  // The filter no longer runs once it was aborted, or failed and is gone.
  const auto stopped = [this, filter](const itk::EventObject &) {
    if (m_Monitor)
      m_Monitor->ClearRunningFilter(filter);
  };
  filter->AddObserver(itk::AbortEvent(), stopped);
  filter->AddObserver(itk::DeleteEvent(), stopped);
  filter->AddObserver(itk::ProgressEvent(), [this, filter](const itk::EventObject &) {
    if (!m_Monitor)
      return;
    if (m_Monitor->GetAbortPipeline())
      filter->AbortGenerateDataOn();
    m_Monitor->SetProgress(Fraction(filter->GetProgress()));
  });
  filter->AddObserver(itk::EndEvent(), [this, name, filter](const itk::EventObject &) {
    if (m_Monitor)
      m_Monitor->ClearRunningFilter(filter);
    m_Times.emplace_back(name, std::chrono::duration<double>(Clock::now() - m_Start).count());
    ++m_Done;
    if (m_Monitor)
      m_Monitor->SetProgress(Fraction(0.0));
  });
}

void
PipelineSteps::Begin(const std::string & name)
{
  this->ThrowIfAborted();
  m_Times.emplace_back(name, 0.0);
  m_Start = Clock::now();
  if (m_Monitor)
    m_Monitor->BeginStep(name, nullptr, Fraction(0.0));
}

void
PipelineSteps::End()
{
  m_Times.back().second = std::chrono::duration<double>(Clock::now() - m_Start).count();
  ++m_Done;
  if (m_Monitor)
    m_Monitor->EndStep(Fraction(0.0));
}
} // namespace tubevote
