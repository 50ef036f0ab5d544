// A minimal complex number over any real scalar, including ceres::Jet.
// std::complex<T> is only specified for float/double/long double, and the flows must be
// differentiable by forward-mode automatic differentiation, so they use this instead.
#pragma once

#include <cmath>
#include <type_traits>

namespace stickslip {

template <class T>
struct Complex {
  T re{0.0};
  T im{0.0};

  Complex() = default;
  Complex(const T& r, const T& i) : re(r), im(i) {}
  explicit Complex(const T& r) : re(r), im(0.0) {}

  friend Complex operator+(const Complex& a, const Complex& b) { return {a.re + b.re, a.im + b.im}; }
  friend Complex operator-(const Complex& a, const Complex& b) { return {a.re - b.re, a.im - b.im}; }
  friend Complex operator-(const Complex& a) { return {-a.re, -a.im}; }
  friend Complex operator*(const Complex& a, const Complex& b) {
    return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
  }
  friend Complex operator*(const Complex& a, const T& s) { return {a.re * s, a.im * s}; }
  friend Complex operator*(const T& s, const Complex& a) { return {a.re * s, a.im * s}; }
  friend Complex operator/(const Complex& a, const T& s) { return {a.re / s, a.im / s}; }
  // Plain numbers when T is not one (T = ceres::Jet).
  template <class U, std::enable_if_t<std::is_arithmetic_v<U> && !std::is_same_v<U, T>, int> = 0>
  friend Complex operator*(const Complex& a, U s) {
    return {a.re * s, a.im * s};
  }
  // Smith's algorithm: no overflow or needless loss for badly scaled denominators.
  friend Complex operator/(const Complex& a, const Complex& b) {
    using std::abs;
    if (abs(b.re) >= abs(b.im)) {
      const T r = b.im / b.re;
      const T den = b.re + b.im * r;
      return {(a.re + a.im * r) / den, (a.im - a.re * r) / den};
    }
    const T r = b.re / b.im;
    const T den = b.re * r + b.im;
    return {(a.re * r + a.im) / den, (a.im * r - a.re) / den};
  }
  Complex& operator+=(const Complex& b) { re += b.re; im += b.im; return *this; }
  Complex& operator-=(const Complex& b) { re -= b.re; im -= b.im; return *this; }
};

// |z|, without needless overflow.
template <class T>
T abs(const Complex<T>& z) {
  using std::hypot;
  return hypot(z.re, z.im);
}

template <class T>
Complex<T> exp(const Complex<T>& z) {
  using std::cos;
  using std::exp;
  using std::sin;
  const T m = exp(z.re);
  return {m * cos(z.im), m * sin(z.im)};
}

// e^z - 1, accurate for small |z| (the real part cancels otherwise).
template <class T>
Complex<T> expm1(const Complex<T>& z) {
  using std::cos;
  using std::exp;
  using std::expm1;
  using std::sin;
  const T s = sin(z.im * 0.5);
  return {expm1(z.re) * cos(z.im) - 2.0 * s * s, exp(z.re) * sin(z.im)};
}

// e^{iθ}
template <class T>
Complex<T> unit_phasor(const T& theta) {
  using std::cos;
  using std::sin;
  return {cos(theta), sin(theta)};
}

}  // namespace stickslip
