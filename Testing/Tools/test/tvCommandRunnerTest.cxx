/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *
 *  RunCommand (tvCommandRunner.h) on small shell programs: what it
 *  captures, that arguments need no quoting, the timeout (SIGTERM, then
 *  SIGKILL, also for the programs the command starts), SIGINT after a
 *  marker, the environment and the working directory.
 *=========================================================================*/
#include "tvCommandRunner.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>

using tubevote::testing::CommandOptions;
using tubevote::testing::CommandResult;
using tubevote::testing::RunCommand;

TEST(CommandRunner, CapturesStdoutStderrAndExitCode)
{
  const CommandResult r = RunCommand({ "/bin/sh", "-c", "printf out; printf err >&2; exit 3" });
  EXPECT_EQ(r.exitCode, 3) << r;
  EXPECT_EQ(r.signal, 0) << r;
  EXPECT_FALSE(r.timedOut) << r;
  EXPECT_EQ(r.out, "out");
  EXPECT_EQ(r.err, "err");
  EXPECT_GT(r.peakRSSBytes, 0.0);
}

TEST(CommandRunner, ArgumentsReachTheProgramUnchanged)
{
  const CommandResult r = RunCommand({ "printf", "%s|", "a b", "it's", "$HOME", "\"q\"", "", "*" });
  ASSERT_EQ(r.exitCode, 0) << r;
  EXPECT_EQ(r.out, "a b|it's|$HOME|\"q\"||*|");
}

TEST(CommandRunner, LargeOutputOnBothStreams)
{
  // More than a pipe buffer on each stream: both are read while it runs.
  const CommandResult r =
    RunCommand({ "/bin/sh", "-c", "head -c 300000 /dev/zero; head -c 200000 /dev/zero >&2; echo end" });
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out.size(), 300004u);
  EXPECT_EQ(r.err.size(), 200000u);
}

TEST(CommandRunner, TimeoutTerminatesTheProgramAndSaysSo)
{
  CommandOptions o;
  o.timeout = 0.5;
  const CommandResult r = RunCommand({ "sleep", "30" }, o);
  EXPECT_TRUE(r.timedOut) << r;
  EXPECT_EQ(r.signal, SIGTERM) << r;
  EXPECT_EQ(r.exitCode, -1) << r;
  EXPECT_LT(r.seconds, 5.0) << r;
}

TEST(CommandRunner, TimeoutReachesTheProgramsItStarted)
{
  // The shell waits for its sleep, which holds the pipes: both get SIGTERM.
  CommandOptions o;
  o.timeout = 0.5;
  const CommandResult r = RunCommand({ "/bin/sh", "-c", "sleep 30; echo done" }, o);
  EXPECT_TRUE(r.timedOut) << r;
  EXPECT_EQ(r.out, "");
  EXPECT_LT(r.seconds, 5.0) << r;
}

TEST(CommandRunner, IgnoredSigtermIsFollowedBySigkill)
{
  CommandOptions o;
  o.timeout = 0.2;
  const CommandResult r = RunCommand({ "/bin/sh", "-c", "trap '' TERM; exec sleep 30" }, o);
  EXPECT_TRUE(r.timedOut) << r;
  EXPECT_EQ(r.signal, SIGKILL) << r;
  EXPECT_GT(r.seconds, 5.0) << r;
  EXPECT_LT(r.seconds, 15.0) << r;
}

TEST(CommandRunner, SigintAfterTheMarkerAppearsOnStderr)
{
  CommandOptions o;
  o.interruptAfter = 0.0;
  o.interruptMarker = "ready";
  bool called = false;
  o.beforeInterrupt = [&called] { called = true; };
  const CommandResult r = RunCommand({ "/bin/sh", "-c", "sleep 0.3; echo ready >&2; exec sleep 30" }, o);
  EXPECT_TRUE(called);
  EXPECT_FALSE(r.timedOut) << r;
  EXPECT_EQ(r.signal, SIGINT) << r;
  EXPECT_GE(r.secondsAfterInterrupt, 0.0) << r;
  EXPECT_LT(r.secondsAfterInterrupt, 2.0) << r;
  EXPECT_GE(r.seconds, 0.3) << r;
}

TEST(CommandRunner, EnvironmentAddedOrAlone)
{
  ::setenv("TV_RUNNER_INHERITED", "inherited", 1);
  CommandOptions o;
  o.environment["TV_RUNNER_ADDED"] = "added value";
  const CommandResult both = RunCommand({ "/bin/sh", "-c", "echo \"$TV_RUNNER_INHERITED,$TV_RUNNER_ADDED\"" }, o);
  EXPECT_EQ(both.out, "inherited,added value\n") << both;
  o.clearEnvironment = true;
  const CommandResult alone = RunCommand({ "/bin/sh", "-c", "echo \"$TV_RUNNER_INHERITED,$TV_RUNNER_ADDED\"" }, o);
  EXPECT_EQ(alone.out, ",added value\n") << alone;
  ::unsetenv("TV_RUNNER_INHERITED");
}

TEST(CommandRunner, WorkingDirectory)
{
  CommandOptions o;
  o.workingDirectory = "/";
  const CommandResult r = RunCommand({ "pwd" }, o);
  EXPECT_EQ(r.out, "/\n") << r;
  o.workingDirectory = "/nonexistent-folder-of-the-runner-test";
  const CommandResult bad = RunCommand({ "pwd" }, o);
  EXPECT_EQ(bad.exitCode, 127) << bad;
  EXPECT_NE(bad.err.find("cannot enter /nonexistent-folder-of-the-runner-test"), std::string::npos) << bad;
}

TEST(CommandRunner, MissingProgramExits127WithTheReason)
{
  const CommandResult r = RunCommand({ "/nonexistent/program", "x" });
  EXPECT_EQ(r.exitCode, 127) << r;
  EXPECT_NE(r.err.find("cannot run /nonexistent/program: No such file or directory"), std::string::npos) << r;
  EXPECT_THROW(RunCommand({}), std::invalid_argument);
}

TEST(CommandRunner, StdinIsEmpty)
{
  const CommandResult r = RunCommand({ "cat" });
  EXPECT_EQ(r.exitCode, 0) << r;
  EXPECT_EQ(r.out, "");
}
