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

/** A temporary output file to remove if the run is interrupted, or a
 * staging folder to remove once its registered files are gone. */
void
RegisterTemporaryFile(const std::string & path);

/** Forget the registered files (after they were renamed). */
void
ClearTemporaryFiles();

/** Test hook: when the environment variable TUBEVOTE_TEST_PAUSE equals
 * `point` (a step name such as "accumulation", or "commit" for the moment
 * all temporaries are written and none is renamed yet), print
 * "tubevote: paused at <point>" to stderr and sleep up to 60 s. The tests
 * send SIGINT there, so that interruption is tested at a known point of the
 * run instead of after a guessed delay. Does nothing when unset. */
void
PauseForTesting(const std::string & point);
} // namespace tubevote

#endif
