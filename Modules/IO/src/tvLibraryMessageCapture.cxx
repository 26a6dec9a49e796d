/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvLibraryMessageCapture.h"

#include "tvInputError.h"

#include <iostream>
#include <vector>

namespace tubevote
{
namespace detail
{
namespace
{
/** An itk::OutputWindow that records messages instead of printing them. */
class RecordingOutputWindow : public itk::OutputWindow
{
public:
  using Self = RecordingOutputWindow;
  using Pointer = itk::SmartPointer<Self>;
  itkTypeMacro(RecordingOutputWindow, itk::OutputWindow);
  static Pointer
  New()
  {
    Pointer window = new Self;
    window->UnRegister();
    return window;
  }

  void
  DisplayText(const char * text) override
  {
    if (text != nullptr)
    {
      m_Text += OneLineMessage(text) + "\n";
    }
  }

  std::string m_Text;

protected:
  RecordingOutputWindow() = default;
  ~RecordingOutputWindow() override = default;
};

/** The recorded messages, one a line, without empty ones. */
std::vector<std::string>
Messages(const std::string & text)
{
  std::istringstream       in(text);
  std::vector<std::string> lines;
  std::string              line;
  while (std::getline(in, line))
  {
    line = OneLineMessage(line);
    if (!line.empty())
    {
      lines.push_back(line);
    }
  }
  return lines;
}
} // namespace

LibraryMessageCapture::LibraryMessageCapture()
  : m_PreviousWindow(itk::OutputWindow::GetInstance())
  , m_Window(RecordingOutputWindow::New().GetPointer())
{
  itk::OutputWindow::SetInstance(m_Window);
  m_PreviousCerr = std::cerr.rdbuf(m_Cerr.rdbuf());
}

LibraryMessageCapture::~LibraryMessageCapture()
{
  std::cerr.rdbuf(m_PreviousCerr);
  itk::OutputWindow::SetInstance(m_PreviousWindow);
}

std::string
LibraryMessageCapture::GetText() const
{
  return m_Cerr.str() + "\n" + static_cast<const RecordingOutputWindow *>(m_Window.GetPointer())->m_Text;
}

std::string
LibraryMessageCapture::GetDataLossMessage() const
{
  // Words of MetaIO's, ITK's and zlib's messages for a short or damaged read.
  // MetaIO's "cannot construct file" and "cannot open slice": a slice of a
  // multi-file MetaImage (ElementDataFile "name%d.raw ..." or LIST) is
  // missing, and MetaIO reads on with zeros in its place.
  static const char * const lost[] = { "not read completely", "truncat",   "unexpected end", "short read",
                                       "read only",           "premature", "incomplete",     "data error",
                                       "incorrect",           "corrupt",   "zlib",           "inflate",
                                       "cannot construct",    "cannot open" };
  for (const auto & message : Messages(GetText()))
  {
    std::string lower = message;
    for (char & c : lower)
    {
      c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    for (const char * word : lost)
    {
      if (lower.find(word) != std::string::npos)
      {
        return message;
      }
    }
  }
  return {};
}

std::string
LibraryMessageCapture::GetFirstMessage() const
{
  const auto messages = Messages(GetText());
  return messages.empty() ? std::string() : messages.front();
}
} // namespace detail
} // namespace tubevote
