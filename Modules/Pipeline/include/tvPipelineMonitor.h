/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvPipelineMonitor_h
#define tvPipelineMonitor_h

#include "itkEventObject.h"
#include "itkImage.h"
#include "itkObject.h"
#include "itkObjectFactory.h"
#include "itkProcessObject.h"

#include <atomic>
#include <mutex>
#include <cstdint>
#include <string>

namespace tubevote
{
/** A step of RunPipeline begins: PipelineMonitor::GetStepName() and
 * GetStepFilter(). With a filter, that filter's own StartEvent,
 * ProgressEvent and EndEvent follow (observe them for the step's progress);
 * without one, PipelineStepEndEvent ends the step. */
itkEventMacroDeclaration(PipelineStepEvent, itk::AnyEvent);
/** A step without a filter (e.g. "estimate r_max") ended. */
itkEventMacroDeclaration(PipelineStepEndEvent, itk::AnyEvent);
/** The maps are final (PipelineMonitor::GetMaps()) while the graph is still
 * extracted: a front end may write them on its own thread meanwhile. */
itkEventMacroDeclaration(PipelineMapsEvent, itk::AnyEvent);

/** The maps of a run, on the accumulation grid (volumes: the input grid
 * cropped to the points plus the ray length). */
struct PipelineMaps
{
  itk::Image<uint32_t, 3>::ConstPointer accumulation;
  itk::Image<float, 3>::ConstPointer    confidence;
  itk::Image<float, 3>::ConstPointer    radius;
  /** Where the confidence and the radius can be nonzero (the voted region). */
  itk::ImageRegion<3> votedRegion;
};

/** \class PipelineMonitor
 * \brief What RunPipeline reports while it runs, and how to stop it.
 *
 * RunPipeline invokes on it PipelineStepEvent at the start of every step
 * (GetStepName(), GetStepFilter()), PipelineStepEndEvent at the end of a
 * step without a filter, PipelineMapsEvent once the maps are final
 * (GetMaps()), and itk::ProgressEvent whenever the running filter reports
 * progress (GetProgress(): the whole run, in [0, 1]; it may come from a
 * worker thread). A front end draws its progress from these; the pipeline
 * itself never prints.
 *
 * AbortPipeline() sets the AbortGenerateData flag of the filter that runs
 * at that moment (and of any that starts later); the filters poll it
 * between blocks of work (the accumulation, the normal smoothing), or at
 * their progress reports, and RunPipeline throws itk::ProcessAborted before
 * the next step at the latest.
 *
 * \sa RunPipeline
 * \ingroup TubeVotePipeline
 */
class PipelineMonitor : public itk::Object
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PipelineMonitor);

  using Self = PipelineMonitor;
  using Superclass = itk::Object;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(PipelineMonitor, itk::Object);

  /** The step that runs now ("" before the first). */
  const std::string &
  GetStepName() const
  {
    return m_StepName;
  }
  /** Its filter, or nullptr for a step without one. */
  itk::ProcessObject *
  GetStepFilter() const
  {
    return m_StepFilter;
  }
  /** Progress of the whole run, in [0, 1]. */
  double
  GetProgress() const
  {
    return m_Progress.load();
  }
  /** The maps, once PipelineMapsEvent was invoked (empty before). */
  const PipelineMaps &
  GetMaps() const
  {
    return m_Maps;
  }

  /** Ask the run to stop (thread-safe). */
  void
  AbortPipeline();
  bool
  GetAbortPipeline() const
  {
    return m_Abort.load();
  }

  /** Used by RunPipeline. */
  void
  BeginStep(const std::string & name, itk::ProcessObject * filter, double progress);
  void
  EndStep(double progress);
  void
  SetProgress(double progress);
  void
  SetMaps(const PipelineMaps & maps);
  /** The filter that runs now (between its StartEvent and its EndEvent,
   * AbortEvent or DeleteEvent), or nullptr; an abort reaches it at once. */
  void
  SetRunningFilter(itk::ProcessObject * filter);
  /** Clears the running filter if it is `filter`. */
  void
  ClearRunningFilter(const itk::ProcessObject * filter);

protected:
  PipelineMonitor() = default;
  ~PipelineMonitor() override = default;
  void
  PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  std::string          m_StepName;
  itk::ProcessObject * m_StepFilter{ nullptr };
  std::atomic<double>  m_Progress{ 0.0 };
  std::atomic<bool>    m_Abort{ false };
  std::mutex           m_RunningMutex;
  itk::ProcessObject * m_RunningFilter{ nullptr };
  PipelineMaps         m_Maps;
};
} // namespace tubevote

#endif
