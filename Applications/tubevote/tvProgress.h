/*=========================================================================
 *  TubeVote command line: progress and step timing.
 *=========================================================================*/
#ifndef tvProgress_h
#define tvProgress_h

#include "itkProcessObject.h"

#include <chrono>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace tubevote
{
/** How progress is shown: a bar on a terminal, one line per step otherwise,
 * Slicer Execution Model XML tags on stdout when run by 3D Slicer, or
 * nothing (--quiet). */
enum class ProgressStyle
{
  Bar,
  Lines,
  Slicer,
  Quiet
};

/** \class StepReporter
 * \brief Shows progress of the run's steps and keeps their times.
 *
 * Begin(name) ... Update(fraction) ... End() per step; Watch(filter, name)
 * does it from a filter's Start/Progress/End events, so filters never print.
 * Bars and lines go to stderr; Slicer's <filter-progress> tags to stdout,
 * where Slicer reads them for executable CLI modules. */
class StepReporter
{
public:
  StepReporter(ProgressStyle style, std::size_t numberOfSteps);

  void
  Begin(const std::string & name);
  void
  Update(double fraction);
  void
  End();

  /** Observe a filter: its StartEvent begins a step, ProgressEvent
   * updates it, EndEvent ends it. */
  void
  Watch(itk::ProcessObject * filter, const std::string & name);

  const std::vector<std::pair<std::string, double>> &
  GetTimes() const
  {
    return m_Times;
  }

private:
  using Clock = std::chrono::steady_clock;
  ProgressStyle                               m_Style;
  std::size_t                                 m_NumberOfSteps;
  std::size_t                                 m_Step{ 0 };
  std::string                                 m_Name;
  bool                                        m_Open{ false };
  int                                         m_LastPercent{ -1 };
  Clock::time_point                           m_Start;
  std::mutex                                  m_Mutex; // progress may come from worker threads
  std::vector<std::pair<std::string, double>> m_Times;
};
} // namespace tubevote

#endif
