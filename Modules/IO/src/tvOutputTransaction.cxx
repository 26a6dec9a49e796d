/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvOutputTransaction.h"

#include "tvInputError.h"
#include "tvRunRecord.h"
#include "tvWriteError.h"

#include <cerrno>
#include <csignal>
#include <cstdio>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <system_error>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace tubevote
{
namespace fs = std::filesystem;

namespace
{
const char * const LockName = ".tubevote.lock";
const char * const ManifestName = ".tubevote-run";
const char * const StagingTag = ".tvstage-";
const char * const StagingMarker = ".tubevote-staging"; // until the exchange: not yet the folder

/** The folder's commit lock, held while it lives (flock; released by the
 * kernel if the process dies). Retries when the lock file was replaced
 * while waiting (a commit swaps folders: the file is hard-linked along, so
 * it normally stays the same inode). */
class FolderLock
{
public:
  explicit FolderLock(const fs::path & folder)
  {
    const std::string path = (folder / LockName).string();
    for (;;)
    {
      errno = 0;
      m_Fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (m_Fd < 0)
        ThrowWriteError(path, errno, "cannot create the output folder's lock file");
      while (::flock(m_Fd, LOCK_EX) != 0 && errno == EINTR)
      {
      }
      struct stat held, current;
      if (::fstat(m_Fd, &held) == 0 && ::stat(path.c_str(), &current) == 0 && held.st_ino == current.st_ino &&
          held.st_dev == current.st_dev)
        return;
      ::close(m_Fd);
    }
  }
  ~FolderLock() { ::close(m_Fd); }
  FolderLock(const FolderLock &) = delete;
  FolderLock &
  operator=(const FolderLock &) = delete;

private:
  int m_Fd{ -1 };
};

/** The run id and file names of a folder's manifest (empty if none). */
std::string
ReadManifest(const fs::path & folder, std::vector<std::string> & names)
{
  std::ifstream in(folder / ManifestName);
  std::string   line, id;
  if (std::getline(in, line) && line.rfind("tubevote-run ", 0) == 0)
    id = line.substr(13);
  while (std::getline(in, line))
  {
    if (!line.empty())
      names.push_back(line);
  }
  return id;
}

void
WriteManifest(const fs::path & path, const std::string & id, const std::vector<std::string> & names)
{
  errno = 0;
  std::ofstream out(path, std::ios::trunc);
  out << "tubevote-run " << id << "\n";
  for (const auto & name : names)
    out << name << "\n";
  out.flush();
  if (!out)
    ThrowWriteError(path.string(), errno, "cannot write the output folder's manifest");
}

/** The pid in a run id or a ".tvtmp-<pid>." name (0 if none). */
long
PidOf(const std::string & text, std::size_t from)
{
  return std::strtol(text.c_str() + from, nullptr, 10);
}

bool
ProcessIsGone(long pid)
{
  return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

/** A temporary of a dead per-file run (".tvtmp-<pid>.<name>"). */
bool
IsDeadTemporary(const std::string & name)
{
  return name.rfind(".tvtmp-", 0) == 0 && ProcessIsGone(PidOf(name, 7));
}

/** Entries of `from` that belong to neither run: the user's files, the lock. */
std::vector<std::string>
OtherEntries(const fs::path & from, const std::vector<std::string> & runFiles)
{
  const std::set<std::string> skip(runFiles.begin(), runFiles.end());
  std::vector<std::string>    others;
  std::error_code             ec;
  for (const auto & entry : fs::directory_iterator(from, ec))
  {
    const std::string name = entry.path().filename().string();
    if (skip.count(name) == 0 && name != ManifestName && !IsDeadTemporary(name))
      others.push_back(name);
  }
  return others;
}

/** Moves the entries of an old folder (swapped out by a run that then died)
 * that `folder` lacks back into it, and removes the rest. */
void
RecoverOldFolder(const fs::path & old, const fs::path & folder)
{
  std::vector<std::string> runFiles;
  ReadManifest(old, runFiles);
  std::error_code ec;
  for (const auto & name : OtherEntries(old, runFiles))
  {
    if (!fs::exists(fs::symlink_status(folder / name, ec)))
      fs::rename(old / name, folder / name, ec);
  }
  fs::remove_all(old, ec);
}

/** Staging folders of dead runs next to `folder`: an unswapped one (with
 * its marker) is removed, an old folder swapped out by a run that died
 * before removing it gives back what `folder` lacks. */
void
RemoveDeadStagingDirectories(const fs::path & folder, const std::string & own)
{
  const std::string prefix = "." + folder.filename().string() + StagingTag;
  std::error_code   ec;
  std::vector<fs::path> dead;
  for (const auto & entry : fs::directory_iterator(folder.parent_path(), ec))
  {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || entry.path() == own)
      continue;
    const std::string id = name.substr(prefix.size());
    const auto        dash = id.find('-');
    const int         fd = ::open(entry.path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0)
      continue;
    const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    ::close(fd);
    if (free && dash != std::string::npos && ProcessIsGone(PidOf(id, dash + 1)))
      dead.push_back(entry.path());
  }
  for (const auto & path : dead)
  {
    if (fs::exists(path / StagingMarker, ec))
      fs::remove_all(path, ec);
    else
      RecoverOldFolder(path, folder);
  }
}

/** The folder as an absolute path without a trailing separator or
 * symbolic links (a symlinked folder: its target is swapped, the link
 * stays). */
fs::path
NormalFolder(const std::string & folder)
{
  std::error_code ec;
  fs::path        path = fs::canonical(folder, ec);
  if (ec)
    path = fs::absolute(folder).lexically_normal();
  if (path.filename().empty())
    path = path.parent_path();
  return path;
}
} // namespace

OutputTransaction::OutputTransaction(const std::string & outputDirectory, OutputScope scope, const std::string & runId)
  : m_OutputDirectory(outputDirectory.empty() ? std::string(".") : outputDirectory)
  , m_Scope(scope)
  , m_RunId(runId.empty() ? MakeRunId() : runId)
{
  std::error_code ec;
  if (fs::exists(m_OutputDirectory, ec))
  {
    if (!fs::is_directory(m_OutputDirectory, ec))
    {
      throw InputError(m_OutputDirectory, "output path exists and is not a folder");
    }
  }
  else if ((!fs::create_directories(m_OutputDirectory, ec) || ec) && !fs::is_directory(m_OutputDirectory))
  {
    // (A concurrent run may have made it meanwhile: then it is there.)
    ThrowWriteError(m_OutputDirectory, ec.value(), "cannot create the output folder");
  }
  // Probe writability now rather than after a long computation.
  const fs::path probe = fs::path(m_OutputDirectory) / (".tvtmp-" + std::to_string(::getpid()) + ".probe");
  {
    errno = 0;
    std::ofstream out(probe);
    if (!out)
    {
      ThrowWriteError(m_OutputDirectory, errno, "the output folder is not writable");
    }
  }
  fs::remove(probe, ec);
  if (m_Scope == OutputScope::Folder)
    MakeStagingDirectory();
}

void
OutputTransaction::MakeStagingDirectory()
{
  std::error_code ec;
  const fs::path  folder = NormalFolder(m_OutputDirectory);
  const fs::path  cwd = fs::current_path(ec);
  // Swapping the working directory (or one above it) would leave this
  // process, and the user's shell, in the old one.
  const auto mismatch = std::mismatch(folder.begin(), folder.end(), cwd.begin(), cwd.end());
  if (ec || mismatch.first == folder.end())
    return;
  struct stat folderStat, parentStat;
  if (::stat(folder.c_str(), &folderStat) != 0 || ::stat(folder.parent_path().c_str(), &parentStat) != 0 ||
      folderStat.st_dev != parentStat.st_dev)
    return; // a mount point: the staging folder would be on another file system
  // Named by a fresh id (with this pid) even when the run's id was given.
  const fs::path staging = folder.parent_path() / ("." + folder.filename().string() + StagingTag + MakeRunId());
  if (::mkdir(staging.c_str(), 0700) != 0)
    return; // the parent is not writable: per file
  m_StagingLock = ::open(staging.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (m_StagingLock < 0 || ::flock(m_StagingLock, LOCK_EX) != 0)
  {
    if (m_StagingLock >= 0)
      ::close(m_StagingLock);
    m_StagingLock = -1;
    ::rmdir(staging.c_str());
    return;
  }
  m_Staging = staging.string();
  errno = 0;
  if (!std::ofstream(staging / StagingMarker))
    ThrowWriteError(m_Staging, errno, "cannot write into the staging folder");
}

OutputTransaction::~OutputTransaction()
{
  if (!m_Committed)
  {
    Abort();
  }
}

std::string
OutputTransaction::TemporaryPath(const std::string & fileName)
{
  if (fileName.empty() || fileName == "." || fileName == ".." || fileName.find('/') != std::string::npos ||
      fileName.find('\\') != std::string::npos)
  {
    throw InputError(fileName, "output file name must be a plain name without a folder");
  }
  if (m_Committed)
  {
    throw InputError(FinalPath(fileName), "output transaction already committed");
  }
  if (fileName == LockName || fileName == ManifestName || fileName == StagingMarker)
  {
    throw InputError(FinalPath(fileName), "is the output folder's own file");
  }
  for (const auto & e : m_Entries)
  {
    if (e.FileName == fileName)
    {
      return e.Temporary;
    }
  }
  Entry e;
  e.FileName = fileName;
  e.Temporary = m_Staging.empty()
                  ? (fs::path(m_OutputDirectory) / (".tvtmp-" + std::to_string(::getpid()) + "." + fileName)).string()
                  : (fs::path(m_Staging) / fileName).string();
  e.Final = FinalPath(fileName);
  m_Entries.push_back(e);
  return e.Temporary;
}

std::vector<std::string>
OutputTransaction::GetStagingFiles() const
{
  if (m_Staging.empty())
    return {};
  return { (fs::path(m_Staging) / StagingMarker).string(), (fs::path(m_Staging) / ManifestName).string() };
}

std::string
OutputTransaction::FinalPath(const std::string & fileName) const
{
  return (fs::path(m_OutputDirectory) / fileName).string();
}

void
OutputTransaction::Commit()
{
  if (m_Committed)
  {
    throw InputError(m_OutputDirectory, "output transaction committed twice");
  }
  std::error_code ec;
  for (const auto & e : m_Entries)
  {
    if (!fs::is_regular_file(e.Temporary, ec))
    {
      Abort();
      throw InputError(e.Final, "was never written (no temporary file), nothing was committed");
    }
  }
  if (m_Scope == OutputScope::Files)
  {
    RenameEachFile({});
    m_Committed = true;
    return;
  }
  const FolderLock lock(NormalFolder(m_OutputDirectory));
  RemoveDeadStagingDirectories(NormalFolder(m_OutputDirectory), m_Staging);
  std::vector<std::string> previousRun;
  ReadManifest(m_OutputDirectory, previousRun);
  if (m_Staging.empty() || !ExchangeWithStaging(previousRun))
    RenameEachFile(previousRun);
  RemoveStagingDirectory();
  m_Committed = true;
}

bool
OutputTransaction::ExchangeWithStaging(const std::vector<std::string> & previousRun)
{
  const fs::path           folder = NormalFolder(m_OutputDirectory);
  const fs::path           staging(m_Staging);
  std::vector<std::string> runFiles = previousRun;
  std::vector<std::string> names;
  for (const auto & e : m_Entries)
  {
    names.push_back(e.FileName);
    runFiles.push_back(e.FileName);
  }
  std::error_code ec;
  for (const auto & entry : fs::directory_iterator(folder, ec))
  {
    const auto status = entry.symlink_status(ec);
    if (!fs::is_regular_file(status) && !fs::is_symlink(status))
      return false; // a sub-folder: it cannot be hard-linked along, nor replaced by a file
  }
  const auto others = OtherEntries(folder, runFiles);
  WriteManifest(staging / ManifestName, m_RunId, names);
  for (const auto & name : others)
  {
    // The user's files, and the lock file (the same inode: a waiting run
    // keeps waiting on the right lock).
    if (::linkat(AT_FDCWD, (folder / name).c_str(), AT_FDCWD, (staging / name).c_str(), 0) != 0 && errno != ENOENT)
      return false;
  }
  struct stat folderStat;
  if (::stat(folder.c_str(), &folderStat) == 0)
    ::fchmod(m_StagingLock, folderStat.st_mode & 07777);
  fs::remove(staging / StagingMarker, ec); // from here on, a complete folder
  if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, folder.c_str(), RENAME_EXCHANGE) != 0)
    return false; // EINVAL, ENOSYS: not on this file system
  // `staging` now names the old folder: files the user added meanwhile
  // come back, the rest goes.
  RecoverOldFolder(staging, folder);
  return true;
}

void
OutputTransaction::RenameEachFile(const std::vector<std::string> & previousRun)
{
  std::error_code ec;
  for (const auto & e : m_Entries)
  {
    // A rename onto a folder (or any non-file) fails; find it before the
    // first rename so that the previous files stay untouched.
    if (fs::exists(fs::symlink_status(e.Final, ec)) && !fs::is_regular_file(e.Final, ec))
    {
      Abort();
      throw InputError(e.Final, "exists and is not a file, nothing was committed");
    }
  }
  const bool               folderScope = m_Scope == OutputScope::Folder;
  const fs::path           manifest = fs::path(m_OutputDirectory) / ManifestName;
  std::vector<std::string> names, all = previousRun;
  for (const auto & e : m_Entries)
  {
    names.push_back(e.FileName);
    all.push_back(e.FileName);
  }
  if (folderScope)
    WriteManifest(manifest, m_RunId, all); // both runs' files while they mix
  for (const auto & e : m_Entries)
  {
    fs::rename(e.Temporary, e.Final, ec);
    if (ec)
    {
      Abort();
      ThrowWriteError(e.Final, ec.value(), "cannot move the new file into place");
    }
  }
  if (!folderScope)
    return;
  for (const auto & name : previousRun)
  {
    if (std::find(names.begin(), names.end(), name) == names.end())
      fs::remove(fs::path(m_OutputDirectory) / name, ec);
  }
  const fs::path next = fs::path(m_OutputDirectory) / (".tvtmp-" + std::to_string(::getpid()) + ManifestName);
  WriteManifest(next, m_RunId, names);
  fs::rename(next, manifest, ec);
}

void
OutputTransaction::RemoveStagingDirectory()
{
  std::error_code ec;
  if (!m_Staging.empty())
    fs::remove_all(m_Staging, ec);
  if (m_StagingLock >= 0)
    ::close(m_StagingLock);
  m_StagingLock = -1;
}

void
OutputTransaction::Abort()
{
  std::error_code ec;
  for (const auto & e : m_Entries)
  {
    fs::remove(e.Temporary, ec); // a missing temporary is fine
  }
  RemoveStagingDirectory();
}

std::string
NameStagedFilesAsFinal(const std::string & message)
{
  // "/.<folder>.tvstage-<UTC time>-<pid>-<16 hex digits>/" (MakeRunId()).
  static const std::regex staged(R"(/\.([^/]+)\.tvstage-[0-9]{8}T[0-9]{6}Z-[0-9]+-[0-9a-f]{16}/)");
  return std::regex_replace(message, staged, "/$1/");
}

} // namespace tubevote
