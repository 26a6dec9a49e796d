/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvLibraryMessageCapture_h
#define tvLibraryMessageCapture_h

// Private to TubeVoteIO (not installed): keeps what ITK and MetaIO print
// while an image is read, so that a data-loss warning becomes an error.

#include "itkOutputWindow.h"

#include <sstream>
#include <streambuf>
#include <string>

namespace tubevote
{
namespace detail
{
/** \brief RAII guard around an ITK image read.
 *
 * While alive it replaces itk::OutputWindow (ITK's warnings and errors)
 * by one that records the text, and redirects std::cerr (where MetaIO
 * prints "data not read completely" and header errors) into a buffer. The
 * destructor restores both. Not thread-safe (both are process-global);
 * TubeVote reads images from one thread, like VTKErrorCapture.
 * Text printed by C code on the stderr stream (FILE *) is not seen.
 */
class LibraryMessageCapture
{
public:
  LibraryMessageCapture();
  ~LibraryMessageCapture();
  LibraryMessageCapture(const LibraryMessageCapture &) = delete;
  LibraryMessageCapture &
  operator=(const LibraryMessageCapture &) = delete;

  /** Everything recorded so far, one message per line (flattened). */
  std::string
  GetText() const;

  /** The first recorded message that reports lost data (a short read, a
   * truncated or corrupt stream), or "". */
  std::string
  GetDataLossMessage() const;

  /** The first recorded message as one line, or "". */
  std::string
  GetFirstMessage() const;

private:
  itk::OutputWindow::Pointer m_PreviousWindow;
  itk::OutputWindow::Pointer m_Window;
  std::ostringstream         m_Cerr;
  std::streambuf *           m_PreviousCerr{ nullptr };
};
} // namespace detail
} // namespace tubevote

#endif
