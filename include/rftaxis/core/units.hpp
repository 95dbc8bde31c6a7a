#pragma once
// Physical constants and dB conversions. SI units, dB and dBm throughout the project.
#include <cmath>
#include <numbers>

namespace rftaxis {

/// Speed of light in vacuum [m/s], the value ns-3 uses (exact by SI definition).
inline constexpr double kSpeedOfLightMps = 299792458.0;

/// Carrier wavelength lambda = c / f [m]. At 2.4 GHz: 0.1249 m.
inline double wavelength_m(double frequency_hz) { return kSpeedOfLightMps / frequency_hz; }

/// Power ratio -> dB.
inline double ratio_to_db(double ratio) { return 10.0 * std::log10(ratio); }

inline constexpr double kPi = std::numbers::pi;

}  // namespace rftaxis
