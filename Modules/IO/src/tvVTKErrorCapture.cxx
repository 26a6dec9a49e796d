/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvVTKErrorCapture.h"

#include "tvWriteError.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkErrorCode.h>
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

#include <cerrno>
#include <sstream>
#include <vector>

namespace tubevote
{
namespace detail
{
namespace
{
/** A vtkOutputWindow that records messages instead of printing them. */
class RecordingOutputWindow : public vtkOutputWindow
{
public:
  static RecordingOutputWindow *
  New();
  vtkTypeMacro(RecordingOutputWindow, vtkOutputWindow);

  void
  DisplayText(const char * text) override
  {
    if (text != nullptr && m_Errors.empty())
    {
      m_Errors.emplace_back(text);
    }
  }
  void
  DisplayErrorText(const char * text) override
  {
    if (text != nullptr)
    {
      m_Errors.emplace_back(text);
    }
  }
  void
  DisplayWarningText(const char *) override
  {}
  void
  DisplayGenericWarningText(const char *) override
  {}
  void
  DisplayDebugText(const char *) override
  {}

  std::vector<std::string> m_Errors;

protected:
  RecordingOutputWindow() = default;
  ~RecordingOutputWindow() override = default;
};
vtkStandardNewMacro(RecordingOutputWindow);
} // namespace

void
ThrowVTKWriteError(const std::string & path, unsigned long vtkErrorCode, int error)
{
  if (vtkErrorCode == vtkErrorCode::OutOfDiskSpaceError)
  {
    ThrowWriteError(path, ENOSPC);
  }
  ThrowWriteError(path, error, "the VTK writer failed");
}

std::string
OneLine(const std::string & text)
{
  // VTK messages look like "ERROR: In /path/file.cxx, line 123\nvtkFoo (0x..): message\n\n".
  std::istringstream       in(text);
  std::string              line;
  std::vector<std::string> lines;
  while (std::getline(in, line))
  {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\n'))
    {
      line.pop_back();
    }
    if (!line.empty() && line.rfind("ERROR: In ", 0) != 0 && line.rfind("Warning: In ", 0) != 0)
    {
      lines.push_back(line);
    }
  }
  std::string result;
  for (const auto & l : lines)
  {
    result += (result.empty() ? "" : " ") + l;
  }
  // Drop the "vtkXMLPolyDataReader (0x55d...): " object prefix.
  const auto colon = result.find("): ");
  if (result.rfind("vtk", 0) == 0 && colon != std::string::npos)
  {
    result = result.substr(colon + 3);
  }
  return result;
}

struct VTKErrorCapture::Impl
{
  vtkSmartPointer<vtkOutputWindow>       Previous;
  vtkLogger::Verbosity                   PreviousStderrVerbosity{ vtkLogger::VERBOSITY_INFO };
  vtkSmartPointer<RecordingOutputWindow> Window;
  vtkSmartPointer<vtkCallbackCommand>    Callback;
  std::vector<std::string>               ObserverErrors;

  static void
  OnEvent(vtkObject *, unsigned long eventId, void * clientData, void * callData)
  {
    auto * self = static_cast<Impl *>(clientData);
    if (eventId == vtkCommand::ErrorEvent && callData != nullptr)
    {
      self->ObserverErrors.emplace_back(static_cast<const char *>(callData));
    }
  }
};

VTKErrorCapture::VTKErrorCapture()
  : m_Impl(new Impl)
{
  m_Impl->Previous = vtkOutputWindow::GetInstance();
  // VTK 9 logs errors of objects without observers (parsers, executives)
  // through vtkLogger straight to stderr, before the output window sees
  // them: mute that sink while the guard is alive. vtkLogger has no getter
  // for the stderr level; with no file sinks the cutoff equals it.
  m_Impl->PreviousStderrVerbosity = vtkLogger::GetCurrentVerbosityCutoff();
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  m_Impl->Window = vtkSmartPointer<RecordingOutputWindow>::New();
  vtkOutputWindow::SetInstance(m_Impl->Window);
  m_Impl->Callback = vtkSmartPointer<vtkCallbackCommand>::New();
  m_Impl->Callback->SetClientData(m_Impl);
  m_Impl->Callback->SetCallback(&Impl::OnEvent);
}

VTKErrorCapture::~VTKErrorCapture()
{
  vtkOutputWindow::SetInstance(m_Impl->Previous);
  vtkLogger::SetStderrVerbosity(m_Impl->PreviousStderrVerbosity);
  delete m_Impl;
}

void
VTKErrorCapture::Watch(vtkObject * object)
{
  object->AddObserver(vtkCommand::ErrorEvent, m_Impl->Callback);
  object->AddObserver(vtkCommand::WarningEvent, m_Impl->Callback);
}

bool
VTKErrorCapture::HasError() const
{
  return !m_Impl->ObserverErrors.empty() || !m_Impl->Window->m_Errors.empty();
}

std::string
VTKErrorCapture::GetErrorMessage() const
{
  if (!m_Impl->ObserverErrors.empty())
  {
    return OneLine(m_Impl->ObserverErrors.front());
  }
  if (!m_Impl->Window->m_Errors.empty())
  {
    return OneLine(m_Impl->Window->m_Errors.front());
  }
  return {};
}

} // namespace detail
} // namespace tubevote
