/*=========================================================================
 *  TubeVote command line: Ctrl-C handling.
 *=========================================================================*/
#include "tvInterrupt.h"

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <unistd.h>

namespace tubevote
{
namespace
{
// Fixed storage: the handler may only use async-signal-safe calls, so it
// reads plain char arrays and calls unlink() and _exit().
constexpr int      MaximumFiles = 64;
constexpr int      MaximumPath = 4096;
char               g_Paths[MaximumFiles][MaximumPath];
std::atomic<int>   g_Count{ 0 };

extern "C" void
OnInterrupt(int)
{
  const int n = g_Count.load();
  for (int i = 0; i < n && i < MaximumFiles; ++i)
  {
    ::unlink(g_Paths[i]);
  }
  for (int i = 0; i < n && i < MaximumFiles; ++i)
  {
    ::rmdir(g_Paths[i]); // a staging folder, once its files are gone
  }
  const char message[] = "\ntubevote: interrupted\n";
  (void)!::write(STDERR_FILENO, message, sizeof(message) - 1);
  ::_exit(130);
}
} // namespace

void
InstallInterruptHandler()
{
  struct sigaction action;
  std::memset(&action, 0, sizeof(action));
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

void
RegisterTemporaryFile(const std::string & path)
{
  const int i = g_Count.load();
  if (i >= MaximumFiles || path.size() >= MaximumPath)
  {
    return;
  }
  std::memcpy(g_Paths[i], path.c_str(), path.size() + 1);
  g_Count.store(i + 1);
}

void
ClearTemporaryFiles()
{
  g_Count.store(0);
}

void
PauseForTesting(const std::string & point)
{
  const char * wanted = std::getenv("TUBEVOTE_TEST_PAUSE");
  if (wanted == nullptr || point != wanted)
  {
    return;
  }
  const std::string message = "\ntubevote: paused at " + point + "\n";
  (void)!::write(STDERR_FILENO, message.data(), message.size());
  for (int i = 0; i < 600; ++i)
  {
    ::usleep(100000);
  }
}
} // namespace tubevote
