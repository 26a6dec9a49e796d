/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvOutputTransaction_h
#define tvOutputTransaction_h

#include <string>
#include <vector>

namespace tubevote
{
/** What a transaction commits atomically: each file (explicit output paths,
 * e.g. Slicer's), or the whole output folder. */
enum class OutputScope
{
  Files,
  Folder
};

/** \class OutputTransaction
 * \brief All-or-nothing output of a run: a failed run never leaves half
 * written files and never clobbers the results of a previous good run.
 *
 * \code
 *   OutputTransaction tx(outputDir, OutputScope::Folder, MakeRunId());
 *   WriteCenterlineGraphJSON(graph, tx.TemporaryPath("centerline.json"));
 *   WriteCenterlineGraphVTP(graph, tx.TemporaryPath("centerline.vtp"));
 *   tx.Commit();                                        // both, or neither
 * \endcode
 *
 * OutputScope::Folder: the folder is always one run's. Files are written
 * into a hidden sibling staging folder, "<parent>/.<folder>.tvstage-<id>"
 * (MakeRunId(): it names this process; a marker file says it is not yet
 * complete). Commit() takes an advisory lock (flock on "<folder>/.tubevote.lock",
 * so concurrent commits into one folder are serialised and the last one
 * wins), writes the run's manifest ".tubevote-run" (the run id and its file
 * names) into the staging folder, hard-links every other entry of the
 * folder into it (the user's own files are kept; the previous run's files,
 * named by the previous manifest, and the names being replaced are not),
 * and swaps the two folders in one step, renameat2(RENAME_EXCHANGE) (Linux
 * >= 3.15); the old folder is then removed. A SIGKILL at any point leaves
 * either the old folder or the new one. Staging folders of dead runs are
 * removed by the next commit into the folder (a folder is dead when its
 * flock is free and its pid is gone); readers ignore hidden names.
 *
 * Per-file fallback (each rename atomic, the set not; the lock still
 * serialises commits and the manifest lists the union while the renames
 * run): when the staging folder cannot be made next to the folder (parent
 * not writable, another file system), the folder is the working directory
 * or holds entries that cannot be hard-linked (sub-folders), or the file
 * system refuses the exchange. OutputScope::Files: always per file, with
 * temporaries ".tvtmp-<pid>.<name>" in the folder, no lock and no manifest.
 *
 * Without Commit() (an exception, an early return) the destructor deletes
 * the temporaries and leaves the previous files untouched. Not copyable.
 * \sa MakeRunId
 * \ingroup TubeVoteIO
 */
class OutputTransaction
{
public:
  /** \a outputDirectory: created (with parents) if missing. Throws
   * InputError (EnvironmentError) if it cannot be created or is not
   * writable. \a runId: the manifest's run id (default: MakeRunId()). */
  explicit OutputTransaction(const std::string & outputDirectory, OutputScope scope = OutputScope::Files,
                             const std::string & runId = std::string());
  ~OutputTransaction();
  OutputTransaction(const OutputTransaction &) = delete;
  OutputTransaction &
  operator=(const OutputTransaction &) = delete;

  /** Temporary path to write \a fileName to (a plain file name, no folder;
   * otherwise throws InputError). Calling twice with one name returns the
   * same path. */
  std::string
  TemporaryPath(const std::string & fileName);

  /** Where \a fileName will be after Commit(). */
  std::string
  FinalPath(const std::string & fileName) const;

  /** Puts every temporary in place (see the class comment). Throws
   * InputError (and removes the temporaries) if a temporary was never
   * written or a rename fails; then the folder is as before. Calling it
   * twice is an error. */
  void
  Commit();

  /** Deletes the temporaries now (the destructor does it too). */
  void
  Abort();

  const std::string &
  GetOutputDirectory() const
  {
    return m_OutputDirectory;
  }
  const std::string &
  GetRunId() const
  {
    return m_RunId;
  }
  /** The staging folder, empty when the commit is per file. It holds the
   * temporaries and the files GetStagingFiles() names. */
  const std::string &
  GetStagingDirectory() const
  {
    return m_Staging;
  }
  std::vector<std::string>
  GetStagingFiles() const;
  bool
  IsCommitted() const
  {
    return m_Committed;
  }

private:
  struct Entry
  {
    std::string FileName;
    std::string Temporary;
    std::string Final;
  };
  void
  MakeStagingDirectory();
  bool
  ExchangeWithStaging(const std::vector<std::string> & previousRun);
  void
  RenameEachFile(const std::vector<std::string> & previousRun);
  void
  RemoveStagingDirectory();

  std::string        m_OutputDirectory;
  OutputScope        m_Scope;
  std::string        m_RunId;
  std::string        m_Staging;
  int                m_StagingLock{ -1 };
  std::vector<Entry> m_Entries;
  bool               m_Committed{ false };
};
/** \a message with every path into a staging folder named as the file it
 * becomes ("/a/.out.tvstage-<id>/centerline.json" -> "/a/out/centerline.json"):
 * an error message names the file the user asked for. */
std::string
NameStagedFilesAsFinal(const std::string & message);
} // namespace tubevote

#endif
