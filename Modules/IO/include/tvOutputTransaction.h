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
/** \class OutputTransaction
 * \brief All-or-nothing output of a run: a failed run never leaves half
 * written files and never clobbers the results of a previous good run.
 *
 * \code
 *   OutputTransaction tx(outputDir);                    // creates outputDir
 *   WriteCenterlineGraphJSON(graph, tx.TemporaryPath("centerline.json"));
 *   WriteCenterlineGraphVTP(graph, tx.TemporaryPath("centerline.vtp"));
 *   tx.Commit();                                        // renames both
 * \endcode
 *
 * Writers write to a hidden temporary file in the output folder,
 * ".tvtmp-<pid>.<name>" (same folder, so the final rename never crosses file
 * systems; the real extension is kept last so extension-driven writers such
 * as itk::ImageFileWriter still pick the right format). Commit() first
 * checks that every temporary exists, then renames each onto its final
 * name; each rename is atomic (POSIX rename), the set of renames is not.
 * Without Commit() (an exception, an early return) the destructor deletes
 * the temporaries and leaves the previous files untouched.
 *
 * Not copyable. One transaction per output folder at a time.
 * \ingroup TubeVoteIO
 */
class OutputTransaction
{
public:
  /** \a outputDirectory: created (with parents) if missing. Throws
   * InputError if it cannot be created or is not writable. */
  explicit OutputTransaction(const std::string & outputDirectory);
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

  /** Renames every temporary onto its final name. Throws InputError (and
   * removes the remaining temporaries) if a temporary was never written or
   * a rename fails. Calling it twice is an error. */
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
  std::string        m_OutputDirectory;
  std::vector<Entry> m_Entries;
  bool               m_Committed{ false };
};
} // namespace tubevote

#endif
