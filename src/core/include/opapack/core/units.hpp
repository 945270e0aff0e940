#pragma once
/// @file
/// Units used across opapack. Every length is in metres (m), every mass in kilograms (kg),
/// every time in seconds (s) unless a name says otherwise (`_cm`, `_ms`). Densities are kg/m^3
/// internally; the property guide's g/cm^3 figures are converted once, in the properties module.
/// Frames: the container frame has its origin at the inner floor corner, x along the width,
/// y along the length, z up. Heightmaps index cells as [x * ny + y].

namespace opapack {

inline constexpr double kCentimetre = 0.01;          ///< metres per centimetre
inline constexpr double kGramPerCm3 = 1000.0;        ///< kg/m^3 per g/cm^3
inline constexpr double kWaterDensity = 1000.0;      ///< kg/m^3

}  // namespace opapack
