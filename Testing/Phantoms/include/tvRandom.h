/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvRandom_h
#define tvRandom_h

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>

namespace tubevote
{
namespace testing
{
/** \brief A deterministic random source for the phantoms.
 *
 * std::mt19937 is fully specified by the C++ standard, but the standard
 * distributions (std::normal_distribution, ...) are not: their output differs
 * between standard libraries. This class draws raw 32-bit words from
 * std::mt19937 and applies its own transforms (uniform in (0,1), Box-Muller
 * normal), so a phantom made with a given seed is identical everywhere.
 */
class RandomSource
{
public:
  explicit RandomSource(std::uint32_t seed)
    : m_Engine(seed)
  {}

  /** Uniform in the open interval (0, 1), 53-bit resolution. */
  double
  Uniform()
  {
    const std::uint64_t hi = static_cast<std::uint64_t>(m_Engine()) >> 5; // 27 bits
    const std::uint64_t lo = static_cast<std::uint64_t>(m_Engine()) >> 6; // 26 bits
    return (static_cast<double>((hi << 26) | lo) + 0.5) / 9007199254740992.0; // 2^53
  }

  /** Uniform in (a, b). */
  double
  Uniform(double a, double b)
  {
    return a + (b - a) * this->Uniform();
  }

  /** A uniform index in [0, n); n must be > 0. */
  std::size_t
  Index(std::size_t n)
  {
    const auto i = static_cast<std::size_t>(this->Uniform() * static_cast<double>(n));
    return i < n ? i : n - 1;
  }

  /** Standard normal N(0, 1) by the Box-Muller transform (cached pair). */
  double
  Normal()
  {
    if (m_HasSpare)
    {
      m_HasSpare = false;
      return m_Spare;
    }
    const double u1 = this->Uniform();
    const double u2 = this->Uniform();
    const double rho = std::sqrt(-2.0 * std::log(u1));
    const double phi = 6.283185307179586476925 * u2;
    m_Spare = rho * std::sin(phi);
    m_HasSpare = true;
    return rho * std::cos(phi);
  }

  /** N(0, sigma^2). */
  double
  Normal(double sigma)
  {
    return sigma * this->Normal();
  }

private:
  std::mt19937 m_Engine;
  double       m_Spare{ 0.0 };
  bool         m_HasSpare{ false };
};
} // namespace testing
} // namespace tubevote

#endif
