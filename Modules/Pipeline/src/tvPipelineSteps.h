/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvPipelineSteps_h
#define tvPipelineSteps_h

#include "tvPipelineMonitor.h"

#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace tubevote
{
/** \brief RunPipeline's steps (internal): announces each to the monitor,
 * times it, forwards its filter's progress as the run's, and turns an abort
 * request into the filter's AbortGenerateData and, between steps, into
 * itk::ProcessAborted.
 *
 * Watch(filter, name) before the filter runs; Begin(name) ... End() for a
 * step without a filter; ThrowIfAborted() between steps.
 *
 * \ingroup TubeVotePipeline
 */
class PipelineSteps
{
public:
  PipelineSteps(PipelineMonitor * monitor, std::size_t numberOfSteps);

  void
  Watch(itk::ProcessObject * filter, const std::string & name);
  void
  Begin(const std::string & name);
  void
  End();
  void
  ThrowIfAborted() const;

  const std::vector<std::pair<std::string, double>> &
  GetTimes() const
  {
    return m_Times;
  }

private:
  using Clock = std::chrono::steady_clock;
  double
  Fraction(double withinStep) const;

  PipelineMonitor *                           m_Monitor;
  double                                      m_NumberOfSteps;
  std::size_t                                 m_Done{ 0 };
  Clock::time_point                           m_Start;
  std::vector<std::pair<std::string, double>> m_Times;
};
} // namespace tubevote

#endif
