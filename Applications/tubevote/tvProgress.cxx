/*=========================================================================
 *  TubeVote command line: progress and step timing.
 *=========================================================================*/
#include "tvProgress.h"
#include "tvInterrupt.h"

#include "itkCommand.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace tubevote
{
StepReporter::StepReporter(ProgressStyle style, std::size_t numberOfSteps)
  : m_Style(style)
  , m_NumberOfSteps(numberOfSteps)
{}

void
StepReporter::Begin(const std::string & name)
{
  if (m_Open)
  {
    this->End();
  }
  m_Name = name;
  m_Open = true;
  m_LastPercent = -1;
  ++m_Step;
  m_NumberOfSteps = std::max(m_NumberOfSteps, m_Step);
  m_Start = Clock::now();
  switch (m_Style)
  {
    case ProgressStyle::Slicer:
      std::cout << "<filter-start>\n<filter-name>" << name << "</filter-name>\n<filter-comment>" << name
                << "</filter-comment>\n</filter-start>" << std::endl;
      break;
    case ProgressStyle::Lines:
      std::cerr << "[" << m_Step << "/" << m_NumberOfSteps << "] " << name << " ..." << std::endl;
      break;
    case ProgressStyle::Bar:
      this->Update(0.0);
      break;
    case ProgressStyle::Quiet:
      break;
  }
  PauseForTesting(name);
}

void
StepReporter::Update(double fraction)
{
  const std::lock_guard<std::mutex> lock(m_Mutex);
  if (!m_Open)
  {
    return;
  }
  fraction = std::min(1.0, std::max(0.0, fraction));
  const int percent = static_cast<int>(fraction * 100.0);
  if (percent == m_LastPercent)
  {
    return;
  }
  m_LastPercent = percent;
  if (m_Style == ProgressStyle::Bar)
  {
    const int width = 30;
    const int filled = static_cast<int>(fraction * width);
    char      label[64];
    std::snprintf(label, sizeof(label), "[%zu/%zu] %-16.16s", m_Step, m_NumberOfSteps, m_Name.c_str());
    std::cerr << "\r" << label << " [" << std::string(filled, '#') << std::string(width - filled, ' ') << "] "
              << percent << "%" << std::flush;
  }
  else if (m_Style == ProgressStyle::Slicer)
  {
    // Slicer shows the whole run's progress: map the step onto it.
    const double overall = (static_cast<double>(m_Step - 1) + fraction) / static_cast<double>(m_NumberOfSteps);
    std::cout << "<filter-progress>" << overall << "</filter-progress>" << std::endl;
  }
}

void
StepReporter::End()
{
  if (!m_Open)
  {
    return;
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - m_Start).count();
  m_Times.emplace_back(m_Name, seconds);
  if (m_Style == ProgressStyle::Bar)
  {
    m_LastPercent = -1;
    this->Update(1.0);
    char timing[32];
    std::snprintf(timing, sizeof(timing), " %.2f s", seconds);
    std::cerr << timing << std::endl;
  }
  else if (m_Style == ProgressStyle::Lines)
  {
    char timing[64];
    std::snprintf(timing, sizeof(timing), "      done in %.2f s", seconds);
    std::cerr << timing << std::endl;
  }
  else if (m_Style == ProgressStyle::Slicer)
  {
    // The step is done: its share of the whole run (the last step ends at 1).
    std::cout << "<filter-progress>" << static_cast<double>(m_Step) / static_cast<double>(m_NumberOfSteps)
              << "</filter-progress>\n";
    std::cout << "<filter-end>\n<filter-name>" << m_Name << "</filter-name>\n<filter-time>" << seconds
              << "</filter-time>\n</filter-end>" << std::endl;
  }
  m_Open = false;
}

void
StepReporter::Watch(itk::ProcessObject * filter, const std::string & name)
{
  filter->AddObserver(itk::StartEvent(), [this, name](const itk::EventObject &) { this->Begin(name); });
  filter->AddObserver(itk::ProgressEvent(), [this, filter](const itk::EventObject &) {
    this->Update(filter->GetProgress());
  });
  filter->AddObserver(itk::EndEvent(), [this](const itk::EventObject &) { this->End(); });
}
} // namespace tubevote
