/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvRunRecord_h
#define tvRunRecord_h

#include <cstdint>
#include <string>

namespace tubevote
{
/** \brief Which run wrote a set of files: centerline.json's "run" section.
 *
 * Every file of an output folder carries the run's id where its format
 * allows (centerline.json "run", the field data "TubeVoteRunId" of
 * centerline.vtp and thickness.vtp, the
 * markups' top-level "tubevote" object, an SWC comment line, the NRRD key
 * "tubevote_run_id"); the CSV files carry none (a comment line would break
 * CSV readers): they are the run's because the folder is always one run's
 * (OutputTransaction).
 * - id: MakeRunId(); empty: no "run" section is written;
 * - version: TubeVote's version (TUBEVOTE_VERSION_STRING);
 * - inputName, inputBytes, inputCRC32: the input file and its zlib CRC-32
 *   (8 hex digits), empty for an input that is no file (Python arrays);
 * - inputPath: the input's absolute path when the run read it (where
 *   `tubevote report` looks for the surface), empty as inputName.
 * \sa MakeRunRecord, OutputTransaction
 * \ingroup TubeVoteIO */
struct RunRecord
{
  std::string   id;
  std::string   version;
  std::string   inputName;
  std::uint64_t inputBytes{ 0 };
  std::string   inputCRC32;
  std::string   inputPath; // last: the aggregate initialisations of the five above stay valid
};

/** A new run id, "<UTC time>-<pid>-<16 random hex digits>", e.g.
 * "20261218T153012Z-4242-9f1c2b7a00d3e5f6": unique across concurrent runs
 * and usable in a file name. */
std::string
MakeRunId();

/** The record of a run of `id` on the file `inputPath` (its name, size and
 * CRC-32; an empty path records no input). Throws InputError when the file
 * cannot be read. */
RunRecord
MakeRunRecord(const std::string & id, const std::string & inputPath);

/** Throws UsageError unless \a id is empty (a generated id) or 1 to 128
 * letters, digits, '.', '_' or '-': a given run id (the CLI's --run-id) is
 * written into file headers and JSON as it is. */
void
CheckRunId(const std::string & id);

/** TubeVote's version, "major.minor.patch". */
const char *
TubeVoteVersion();
} // namespace tubevote

#endif
