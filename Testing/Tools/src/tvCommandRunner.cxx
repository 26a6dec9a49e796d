/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *
 *  RunCommand: fork, a process group of its own, execvpe; the parent reads
 *  both pipes with poll() and reaps the child with wait4(WNOHANG), so the
 *  timeout and the interrupt are checked every few milliseconds whether the
 *  program writes or not.
 *=========================================================================*/
#include "tvCommandRunner.h"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

extern char ** environ;

namespace tubevote
{
namespace testing
{
namespace
{
using Clock = std::chrono::steady_clock;

/** Seconds between SIGTERM and SIGKILL when the timeout passed. */
constexpr double KillGrace = 5.0;

double
Seconds(Clock::time_point from, Clock::time_point to)
{
  return std::chrono::duration<double>(to - from).count();
}

/** NAME=VALUE entries: this process's environment (unless cleared) with
 * the options' variables set. */
std::vector<std::string>
MakeEnvironment(const CommandOptions & options)
{
  std::map<std::string, std::string> variables;
  if (!options.clearEnvironment)
  {
    for (char ** entry = environ; entry && *entry; ++entry)
    {
      const std::string text(*entry);
      const auto        eq = text.find('=');
      if (eq != std::string::npos)
        variables[text.substr(0, eq)] = text.substr(eq + 1);
    }
  }
  for (const auto & v : options.environment)
    variables[v.first] = v.second;
  std::vector<std::string> entries;
  entries.reserve(variables.size());
  for (const auto & v : variables)
    entries.push_back(v.first + "=" + v.second);
  return entries;
}

/** A null-terminated char* array over `strings` (which must outlive it). */
std::vector<char *>
Pointers(std::vector<std::string> & strings)
{
  std::vector<char *> pointers;
  pointers.reserve(strings.size() + 1);
  for (auto & s : strings)
    pointers.push_back(s.data());
  pointers.push_back(nullptr);
  return pointers;
}

/** In the child after the fork: writes `prefix` and the reason to stderr
 * and exits 127. Async-signal-safe calls only (strerrordesc_np reads a
 * static table, unlike strerror). */
[[noreturn]] void
FailInChild(const std::string & prefix, int error)
{
  const char * reason = ::strerrordesc_np(error);
  ssize_t      ignored = ::write(STDERR_FILENO, prefix.data(), prefix.size());
  if (reason)
    ignored = ::write(STDERR_FILENO, reason, std::strlen(reason));
  ignored = ::write(STDERR_FILENO, "\n", 1);
  (void)ignored;
  ::_exit(127);
}
} // namespace

CommandResult
RunCommand(const std::vector<std::string> & command, const CommandOptions & options)
{
  if (command.empty())
  {
    throw std::invalid_argument("RunCommand: no program given");
  }
  // All the child needs is built before the fork.
  std::vector<std::string> arguments = command;
  std::vector<std::string> environment = MakeEnvironment(options);
  std::vector<char *>      argv = Pointers(arguments);
  std::vector<char *>      envp = Pointers(environment);
  const std::string        cannotRun = "cannot run " + command[0] + ": ";
  const std::string        cannotChdir = "cannot enter " + options.workingDirectory + ": ";

  int outPipe[2], errPipe[2];
  if (::pipe2(outPipe, O_CLOEXEC) != 0)
  {
    throw std::runtime_error(std::string("RunCommand: pipe: ") + std::strerror(errno));
  }
  if (::pipe2(errPipe, O_CLOEXEC) != 0)
  {
    const int error = errno;
    ::close(outPipe[0]);
    ::close(outPipe[1]);
    throw std::runtime_error(std::string("RunCommand: pipe: ") + std::strerror(error));
  }
  const auto  start = Clock::now();
  const pid_t pid = ::fork();
  if (pid < 0)
  {
    const int error = errno;
    for (int fd : { outPipe[0], outPipe[1], errPipe[0], errPipe[1] })
      ::close(fd);
    throw std::runtime_error(std::string("RunCommand: fork: ") + std::strerror(error));
  }
  if (pid == 0)
  {
    ::setpgid(0, 0);
    ::dup2(outPipe[1], STDOUT_FILENO); // dup2 clears O_CLOEXEC on the copy
    ::dup2(errPipe[1], STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0)
      ::dup2(devnull, STDIN_FILENO);
    // The program starts with the default dispositions and no blocked
    // signal, whatever this process set (SIGINT must reach it).
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    if (!options.workingDirectory.empty() && ::chdir(options.workingDirectory.c_str()) != 0)
      FailInChild(cannotChdir, errno);
    ::execvpe(argv[0], argv.data(), envp.data());
    FailInChild(cannotRun, errno);
  }
  // Also here: a signal sent before the child ran setpgid must find the group.
  ::setpgid(pid, pid);
  ::close(outPipe[1]);
  ::close(errPipe[1]);

  CommandResult r;
  pollfd        fds[2] = { { outPipe[0], POLLIN, 0 }, { errPipe[0], POLLIN, 0 } };
  int           open = 2;
  bool          exited = false;
  int           status = 0;
  rusage        usage{};
  auto          end = start;
  bool          interrupted = false;
  auto          interruptTime = start;
  bool          terminated = false;
  auto          terminateTime = start;
  double        markerSeen = options.interruptMarker.empty() ? 0.0 : -1.0;
  while (open > 0 || !exited)
  {
    const auto   now = Clock::now();
    const double elapsed = Seconds(start, now);
    if (markerSeen < 0.0 && r.err.find(options.interruptMarker) != std::string::npos)
      markerSeen = elapsed;
    if (!exited && options.interruptAfter >= 0.0 && !interrupted && markerSeen >= 0.0 &&
        elapsed >= markerSeen + options.interruptAfter)
    {
      if (options.beforeInterrupt)
        options.beforeInterrupt();
      ::kill(-pid, options.interruptSignal);
      interrupted = true;
      interruptTime = Clock::now();
    }
    if (!terminated && elapsed > options.timeout)
    {
      // Also after the child exited: a program it started may still hold the pipes.
      ::kill(-pid, SIGTERM);
      r.timedOut = true;
      terminated = true;
      terminateTime = now;
    }
    if (terminated && Seconds(terminateTime, now) > KillGrace)
      ::kill(-pid, SIGKILL);

    // Negative descriptors are skipped: with both pipes closed this only waits.
    if (::poll(fds, 2, open > 0 ? 20 : 2) < 0 && errno != EINTR)
    {
      const int error = errno;
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
      throw std::runtime_error(std::string("RunCommand: poll: ") + std::strerror(error));
    }
    for (int i = 0; i < 2; ++i)
    {
      if (fds[i].fd >= 0 && (fds[i].revents & (POLLIN | POLLHUP | POLLERR)))
      {
        char          buffer[65536];
        const ssize_t n = ::read(fds[i].fd, buffer, sizeof(buffer));
        if (n > 0)
          (i == 0 ? r.out : r.err).append(buffer, static_cast<std::size_t>(n));
        else if (n == 0 || errno != EINTR)
        {
          ::close(fds[i].fd);
          fds[i].fd = -1;
          --open;
        }
      }
    }
    if (!exited)
    {
      const pid_t done = ::wait4(pid, &status, WNOHANG, &usage);
      if (done < 0 && errno != EINTR)
        status = -1; // not ours to reap (SIGCHLD ignored?): neither exit code nor signal
      if (done == pid || (done < 0 && errno != EINTR))
      {
        exited = true;
        end = Clock::now();
      }
    }
  }
  r.seconds = Seconds(start, end);
  if (interrupted)
    r.secondsAfterInterrupt = Seconds(interruptTime, end);
  r.peakRSSBytes = 1024.0 * static_cast<double>(usage.ru_maxrss);
  if (WIFEXITED(status))
    r.exitCode = WEXITSTATUS(status);
  else if (WIFSIGNALED(status))
    r.signal = WTERMSIG(status);
  return r;
}

std::ostream &
operator<<(std::ostream & os, const CommandResult & r)
{
  return os << "exit " << r.exitCode << ", signal " << r.signal << (r.timedOut ? ", TIMED OUT" : "") << ", "
            << r.seconds << " s\n--- stdout:\n"
            << r.out << "--- stderr:\n"
            << r.err << "---";
}
} // namespace testing
} // namespace tubevote
