/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvRunRecord.h"

#include "tvInputError.h"
#include "tvUsageError.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include <unistd.h>
#include <zlib.h> // linked for the NRRD maps (and by ITK): its CRC-32 is the input checksum

namespace tubevote
{
std::string
MakeRunId()
{
  const std::time_t now = std::time(nullptr);
  std::tm           utc{};
  gmtime_r(&now, &utc);
  char time[32];
  std::strftime(time, sizeof(time), "%Y%m%dT%H%M%SZ", &utc);
  std::random_device                      device;
  std::uniform_int_distribution<unsigned> nibble(0, 15);
  std::string                             random;
  for (int k = 0; k < 16; ++k)
    random += "0123456789abcdef"[nibble(device)];
  return std::string(time) + "-" + std::to_string(::getpid()) + "-" + random;
}

RunRecord
MakeRunRecord(const std::string & id, const std::string & inputPath)
{
  RunRecord record;
  record.id = id;
  record.version = TubeVoteVersion();
  if (inputPath.empty())
    return record;
  record.inputName = std::filesystem::path(inputPath).filename().string();
  std::error_code error;
  record.inputPath = std::filesystem::absolute(inputPath, error).lexically_normal().string();
  errno = 0;
  std::ifstream in(inputPath, std::ios::binary);
  if (!in)
    throw InputError(inputPath, std::string("cannot read the input for its checksum: ") + std::strerror(errno));
  std::vector<char> buffer(std::size_t{ 1 } << 20);
  uLong             crc = crc32(0L, Z_NULL, 0);
  while (in)
  {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    crc = crc32(crc, reinterpret_cast<const Bytef *>(buffer.data()), static_cast<uInt>(got));
    record.inputBytes += got;
  }
  if (in.bad())
    throw InputError(inputPath, "cannot read the input for its checksum");
  char hex[16];
  std::snprintf(hex, sizeof(hex), "%08lx", static_cast<unsigned long>(crc));
  record.inputCRC32 = hex;
  return record;
}

void
CheckRunId(const std::string & id)
{
  const bool plain = std::all_of(id.begin(), id.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '.' || c == '_' || c == '-';
  });
  if (!plain || id.size() > 128 || id == "." || id == "..")
    throw UsageError("run id (--run-id, run_id): use 1 to 128 letters, digits, '.', '_' or '-', got '" + id + "'");
}

const char *
TubeVoteVersion()
{
  return TUBEVOTE_VERSION_STRING;
}
} // namespace tubevote
