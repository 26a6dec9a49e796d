/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvVTKErrorCapture_h
#define tvVTKErrorCapture_h

// Private to TubeVoteIO (not installed): turns VTK reader/writer errors into
// one-line messages instead of text printed on stderr.

#include <string>

class vtkObject;

namespace tubevote
{
namespace detail
{
/** \brief RAII guard used around every VTK read or write.
 *
 * While alive it (0) mutes vtkLogger's stderr sink, (1) replaces the global vtkOutputWindow by one that records
 * the first error/warning text instead of printing it, and (2) observes
 * ErrorEvent/WarningEvent on the objects passed to Watch(). The destructor
 * restores the previous output window. Not thread-safe (VTK's output window
 * is process-global); TubeVote reads files from one thread.
 */
class VTKErrorCapture
{
public:
  VTKErrorCapture();
  ~VTKErrorCapture();
  VTKErrorCapture(const VTKErrorCapture &) = delete;
  VTKErrorCapture &
  operator=(const VTKErrorCapture &) = delete;

  /** Observe errors and warnings of \a object (a reader or writer). */
  void
  Watch(vtkObject * object);

  /** True when an error was reported (warnings do not count). */
  bool
  HasError() const;

  /** The first error message, reduced to one line without VTK's
   * "ERROR: In file.cxx, line N" prefix; empty if none. */
  std::string
  GetErrorMessage() const;

private:
  struct Impl;
  Impl * m_Impl;
};

/** Throws the error of a VTK writer that failed on \a path: disk full when
 * VTK says so (\a vtkErrorCode, the writer's GetErrorCode(), is
 * vtkErrorCode::OutOfDiskSpaceError), else the cause ThrowWriteError finds
 * from \a error (errno right after the write). Never VTK's executive dump. */
[[noreturn]] void
ThrowVTKWriteError(const std::string & path, unsigned long vtkErrorCode, int error);

/** Reduce a multi-line VTK message to its informative last line. */
std::string
OneLine(const std::string & text);

} // namespace detail
} // namespace tubevote

#endif
