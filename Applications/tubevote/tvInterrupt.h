/*=========================================================================
 *  TubeVote command line: Ctrl-C handling.
 *=========================================================================*/
#ifndef tvInterrupt_h
#define tvInterrupt_h

#include <string>

namespace tubevote
{
/** Installs a SIGINT/SIGTERM handler that removes the registered temporary
 * files and exits with status 130 at once (the computation holds no state
 * worth saving; outputs only appear when they are all complete). */
void
InstallInterruptHandler();

/** A temporary output file to remove if the run is interrupted. */
void
RegisterTemporaryFile(const std::string & path);

/** Forget the registered files (after they were renamed). */
void
ClearTemporaryFiles();
} // namespace tubevote

#endif
