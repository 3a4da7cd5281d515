// A SIMD vector of doubles for the element kernels (Google Highway), one lane per element of one colour, and the
// element access that fills it (PackElements): the T and the Lanes of solid_kernel.hpp's templates.
//
// Included only by the translation units compiled for one instruction set (lagrange/kernels_simd.cpp, built once
// per ISA with its -m flags; Highway's static target and namespace follow those flags). Everything here lives in
// that per-ISA namespace, so no inline function of one ISA can stand in for another's at link time.
//
// Bit-identical to the scalar kernel: + − × ÷ and √ are IEEE-rounded per lane as in scalar code; ∛ is std::cbrt per
// lane; the TUs are compiled with -ffp-contract=off (no fused multiply-add the scalar code would not make); selects
// and comparisons are exact. So a lane computes what the scalar kernel computes for that element, bit for bit.
#pragma once
#include <hwy/highway.h>

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "solver/core/types.hpp"

namespace tamale::HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;
using PackTag = hn::ScalableTag<double>;
using IndexTag = hn::RebindToSigned<PackTag>;
inline constexpr int kPackLanes = static_cast<int>(HWY_LANES(double));

struct PackMask {
  hn::Mask<PackTag> m;
  friend PackMask operator&(PackMask a, PackMask b) noexcept { return {hn::And(a.m, b.m)}; }
};

struct Pack {
  hn::Vec<PackTag> v;
  Pack() noexcept : v(hn::Zero(PackTag())) {}
  Pack(double x) noexcept : v(hn::Set(PackTag(), x)) {}  // NOLINT: the kernels mix literals and Packs
  explicit Pack(hn::Vec<PackTag> x) noexcept : v(x) {}
  friend Pack operator+(Pack a, Pack b) noexcept { return Pack(hn::Add(a.v, b.v)); }
  friend Pack operator-(Pack a, Pack b) noexcept { return Pack(hn::Sub(a.v, b.v)); }
  friend Pack operator*(Pack a, Pack b) noexcept { return Pack(hn::Mul(a.v, b.v)); }
  friend Pack operator/(Pack a, Pack b) noexcept { return Pack(hn::Div(a.v, b.v)); }
  friend Pack operator-(Pack a) noexcept { return Pack(hn::Neg(a.v)); }
  Pack& operator+=(Pack b) noexcept { return *this = *this + b; }
  Pack& operator-=(Pack b) noexcept { return *this = *this - b; }
  Pack& operator*=(Pack b) noexcept { return *this = *this * b; }
  friend PackMask operator<(Pack a, Pack b) noexcept { return {hn::Lt(a.v, b.v)}; }
  friend PackMask operator>(Pack a, Pack b) noexcept { return {hn::Gt(a.v, b.v)}; }
  friend PackMask operator>=(Pack a, Pack b) noexcept { return {hn::Ge(a.v, b.v)}; }
};

// lane_math.hpp's operations for Pack (found by argument-dependent lookup from the kernels' templates).
inline Pack vsqrt(Pack x) noexcept { return Pack(hn::Sqrt(x.v)); }
inline Pack vabs(Pack x) noexcept { return Pack(hn::Abs(x.v)); }
inline Pack vselect(PackMask m, Pack a, Pack b) noexcept { return Pack(hn::IfThenElse(m.m, a.v, b.v)); }
inline Pack vmin(Pack a, Pack b) noexcept { return vselect(b < a, b, a); }
inline PackMask vfinite(Pack x) noexcept { return {hn::Eq(hn::Sub(x.v, x.v), hn::Zero(PackTag()))}; }
/// ∛ per lane with the C library's cbrt, as the scalar kernel takes it.
inline Pack vcbrt(Pack x) noexcept {
  alignas(64) double t[kPackLanes];
  hn::Store(x.v, PackTag(), t);
  for (double& a : t) a = std::cbrt(a);
  return Pack(hn::Load(PackTag(), t));
}

/// The element access of the vectorised kernel: up to kPackLanes elements of one colour (no two share a node). A
/// short last chunk repeats its last element in the spare lanes, which are computed and never stored.
struct PackElements {
  using Real = Pack;
  hn::Vec<IndexTag> node_index[8];  // lane l of node_index[i]: the i-th node of element l
  hn::Vec<IndexTag> elem_index, elem12_index;  // e and 12 e per lane
  Index elements[kPackLanes];
  Index nodes[8][kPackLanes];
  int count;

  PackElements(const Index* conn, const Index* first, int n) noexcept : count(n) {
    alignas(64) std::int64_t t[8][kPackLanes], te[kPackLanes], te12[kPackLanes];
    for (int l = 0; l < kPackLanes; ++l) {
      const Index e = first[l < n ? l : n - 1];
      elements[l] = e;
      te[l] = e;
      te12[l] = 12 * static_cast<std::int64_t>(e);
      const Index* nd = conn + 8 * static_cast<std::size_t>(e);
      for (int i = 0; i < 8; ++i) {
        nodes[i][l] = nd[i];
        t[i][l] = nd[i];
      }
    }
    for (int i = 0; i < 8; ++i) node_index[i] = hn::Load(IndexTag(), t[i]);
    elem_index = hn::Load(IndexTag(), te);
    elem12_index = hn::Load(IndexTag(), te12);
  }
  Pack node(const double* a, int i) const noexcept { return Pack(hn::GatherIndex(PackTag(), a, node_index[i])); }
  Pack elem(const double* a) const noexcept { return Pack(hn::GatherIndex(PackTag(), a, elem_index)); }
  Pack elem12(const double* a, int j) const noexcept { return Pack(hn::GatherIndex(PackTag(), a + j, elem12_index)); }
  void add_node(double* a, int i, Pack v) const noexcept {
    alignas(64) double t[kPackLanes];
    hn::Store(v.v, PackTag(), t);
    for (int l = 0; l < count; ++l) a[nodes[i][l]] += t[l];
  }
  void set_elem(double* a, Pack v) const noexcept {
    alignas(64) double t[kPackLanes];
    hn::Store(v.v, PackTag(), t);
    for (int l = 0; l < count; ++l) a[elements[l]] = t[l];
  }
  void set_elem12(double* a, int j, Pack v) const noexcept {
    alignas(64) double t[kPackLanes];
    hn::Store(v.v, PackTag(), t);
    for (int l = 0; l < count; ++l) a[12 * static_cast<std::size_t>(elements[l]) + j] = t[l];
  }
};

}  // namespace tamale::HWY_NAMESPACE
