// The few operations of the element kernels that a C++ operator does not spell, for one element at a time (double).
// The kernels are templates on their number type T: T = double here, or a vector of elements of one colour
// (lagrange/simd_pack.hpp, which gives the same names for its type). Every overload computes each lane exactly as
// these do, so a vectorised kernel reproduces the scalar one bit for bit.
#pragma once
#include <cmath>

namespace tamale {

inline double vsqrt(double x) noexcept { return std::sqrt(x); }
inline double vcbrt(double x) noexcept { return std::cbrt(x); }
inline double vabs(double x) noexcept { return std::fabs(x); }
/// m ? a : b (both are evaluated: the kernels only select between finite expressions of the same inputs).
inline double vselect(bool m, double a, double b) noexcept { return m ? a : b; }
/// std::min(a, b): b < a ? b : a.
inline double vmin(double a, double b) noexcept { return b < a ? b : a; }
/// True for a finite x (x − x is 0 for finite x, NaN for ±∞ and NaN).
inline bool vfinite(double x) noexcept { return x - x == 0.0; }

}  // namespace tamale
