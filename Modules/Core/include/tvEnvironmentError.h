/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvEnvironmentError_h
#define tvEnvironmentError_h

#include "tvInputError.h"

namespace tubevote
{
/** \class EnvironmentError
 * \brief Thrown when the machine, not the input, stops a run: the disk is
 * full, an output folder is missing (removed during the run) or not
 * writable (permissions, read-only file system).
 *
 * what() is one line naming the file, the cause and what to do, e.g.
 * "out/centerline.vtp: disk full (no space left on the device): free some
 * space or write elsewhere (--output-dir)". The command line exits with 3
 * for it (2 is bad input). It derives from InputError so that callers that
 * catch every one-line file error keep doing so; catch it first to tell
 * the two apart.
 *
 * \sa InputError, ThrowWriteError
 * \ingroup TubeVoteCore
 */
class EnvironmentError : public InputError
{
public:
  /** \a path: the file or folder; \a problem: the cause and the remedy. */
  EnvironmentError(const std::string & path, const std::string & problem)
    : InputError(path, problem)
  {}
};
} // namespace tubevote

#endif
