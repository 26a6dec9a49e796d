/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvIOTestUtilities_h
#define tvIOTestUtilities_h

// Helpers shared by the TubeVoteIO tests: a fresh temp folder per test and
// small file writers.

#include "tvInputError.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <string>

#include <unistd.h>

namespace tubevote
{
namespace testing
{
/** A fresh folder under the system temp dir, removed at destruction. */
class TempDir
{
public:
  TempDir()
  {
    const auto * info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string  name = std::string("tvio-") + (info ? info->test_suite_name() : "x") + "-" +
                       (info ? info->name() : "y") + "-" + std::to_string(::getpid());
    m_Path = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(m_Path);
    std::filesystem::create_directories(m_Path);
  }
  ~TempDir()
  {
    std::error_code ec;
    std::filesystem::remove_all(m_Path, ec);
  }
  std::string
  operator/(const std::string & name) const
  {
    return (m_Path / name).string();
  }
  const std::filesystem::path &
  Path() const
  {
    return m_Path;
  }

private:
  std::filesystem::path m_Path;
};

inline void
WriteFile(const std::string & path, const std::string & content)
{
  std::ofstream out(path, std::ios::binary);
  out << content;
}

/** Runs \a f, expects an InputError whose message contains every one of
 * \a words, and returns the message. */
inline std::string
ExpectInputError(const std::function<void()> & f, std::initializer_list<std::string> words)
{
  try
  {
    f();
  }
  catch (const InputError & e)
  {
    const std::string message = e.what();
    if (std::getenv("TUBEVOTE_PRINT_ERRORS") != nullptr) // to review the wording by eye
    {
      std::cout << "  InputError: " << message << std::endl;
    }
    for (const auto & w : words)
    {
      EXPECT_NE(message.find(w), std::string::npos) << "message '" << message << "' lacks '" << w << "'";
    }
    EXPECT_EQ(message.find('\n'), std::string::npos) << "message is not one line: " << message;
    return message;
  }
  catch (const std::exception & e)
  {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected InputError, nothing was thrown";
  return {};
}
} // namespace testing
} // namespace tubevote

#endif
