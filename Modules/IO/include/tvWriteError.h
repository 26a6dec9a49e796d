/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvWriteError_h
#define tvWriteError_h

#include <string>

namespace tubevote
{
/** Throws the one-line error of a failed write of \a path (a file or a
 * folder), named by its cause:
 * - disk full (ENOSPC, EDQUOT, or no free block left on the file system):
 *   EnvironmentError "disk full (no space left on the device): ...";
 * - the folder missing (ENOENT, or the parent folder is gone):
 *   EnvironmentError "the folder ... does not exist: ...";
 * - no permission (EACCES, EPERM) or a read-only file system (EROFS):
 *   EnvironmentError "permission denied ..." / "read-only file system ...";
 * - a part of the path is a file (ENOTDIR): InputError (a bad path given);
 * - otherwise EnvironmentError "cannot write (<what>)".
 *
 * \a error: the errno of the failed call, or 0 when the library that
 * failed does not keep it (the file system is then inspected).
 * \a what: the writer's own short reason, used only in the last case
 * (one line, no object addresses).
 *
 * \sa EnvironmentError
 */
[[noreturn]] void
ThrowWriteError(const std::string & path, int error, const std::string & what = std::string());
} // namespace tubevote

#endif
