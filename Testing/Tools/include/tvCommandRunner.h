/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvCommandRunner_h
#define tvCommandRunner_h

#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace tubevote
{
namespace testing
{
/** How RunCommand() runs a program. Times in seconds. */
struct CommandOptions
{
  /** Wall-time limit. When it passes, the program's process group gets
   * SIGTERM, and SIGKILL 5 s later if still alive; the result says
   * timedOut. Default 60 s. */
  double timeout{ 60.0 };
  /** >= 0: send SIGINT (as Ctrl-C does) to the process group this long
   * after the start, or after interruptMarker appeared on stderr.
   * Default -1: never. */
  double interruptAfter{ -1.0 };
  /** If set, interruptAfter counts from the moment stderr first contains
   * this text (so that the program is really running, past its start-up). */
  std::string interruptMarker;
  /** The signal interruptAfter sends: SIGINT (2) by default; SIGKILL (9)
   * kills the program where it stands. */
  int interruptSignal{ 2 };
  /** Called just before SIGINT is sent (e.g. to look at the files then). */
  std::function<void()> beforeInterrupt;
  /** Folder the program runs in; empty: this process's. */
  std::string workingDirectory;
  /** Start from an empty environment (as `env -i`) instead of this
   * process's. Default false. */
  bool clearEnvironment{ false };
  /** Variables set for the program (added, or replacing this process's). */
  std::map<std::string, std::string> environment;
};

/** What a program did. */
struct CommandResult
{
  int         exitCode{ -1 }; ///< -1 when killed by a signal (or not started)
  int         signal{ 0 };    ///< the signal that killed it, 0 if none
  bool        timedOut{ false }; ///< killed because CommandOptions::timeout passed
  std::string out;            ///< stdout
  std::string err;            ///< stderr
  double      seconds{ 0.0 }; ///< wall time
  double      secondsAfterInterrupt{ -1.0 }; ///< from SIGINT to exit; -1: no SIGINT sent
  /** Peak resident size, bytes (wait4's ru_maxrss). Linux counts in it at
   * least the resident size of this process at the fork, so it is the
   * program's own peak only when that is larger. */
  double peakRSSBytes{ 0.0 };
};

/** \brief Runs a program, given as its argument vector (argv[0] is the
 * program, looked up on PATH when it has no '/'), without a shell: no
 * quoting, no word splitting. Captures stdout, stderr, the exit code or
 * signal, the wall time and the peak RSS; stdin is /dev/null. The program
 * runs in a process group of its own, so the timeout and the interrupt
 * reach the programs it starts too.
 *
 * A program that cannot be started exits 127 with the reason on stderr,
 * as a shell would. Throws std::invalid_argument for an empty command and
 * std::runtime_error when no pipe or process can be made.
 *
 * The tests that run the tubevote executable (Testing/CLI, CLILabels,
 * Slicer, Validation) all use it. */
CommandResult
RunCommand(const std::vector<std::string> & command, const CommandOptions & options = CommandOptions());

/** The exit code or signal, the time, stdout and stderr: for a failing
 * assertion's message. */
std::ostream &
operator<<(std::ostream & os, const CommandResult & result);
} // namespace testing
} // namespace tubevote

#endif
