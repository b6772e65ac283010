// The CPU back end's form of the virtual-obstacle kernel: four samples of a row at once, one per SSE lane.
// Every function mirrors the function of the same name in shaders/vobs_kernel.glsl operation for operation
// (the same binary32 + - * / sqrt floor and comparisons on the same operands in the same order; packed SSE
// arithmetic is IEEE-exact per lane and this file is compiled with -ffp-contract=off), so each lane computes
// the floats the scalar kernel computes for its sample. The early returns of the scalar kernel become lane
// masks (a failed lane goes on with meaningless floats that no later answer uses), its branches selects.
// The separating-axis test of the few candidate pairs runs per lane in the scalar kernel itself
// (vobs_glsl_kernel.hpp). Tested against the scalar kernel, joints and maps, bit for bit (vobs_test.cpp).
// Without SSE2 (a build for another architecture) the same entry points run the scalar kernel per sample.
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <bit>
#include <climits>
#include <cstdint>
#include <vector>

#include "vobs_cpu_kernel.hpp"
#include "vobs_glsl_kernel.hpp"

namespace aramis::fluid::detail {

std::vector<float> kernelLaneSplats(const std::vector<float>& data) {
  std::vector<float> out(data.size() * kKernelLanes);
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = data[k / kKernelLanes];
  return out;
}

#if defined(__SSE2__)

namespace {

using vf = __m128;                                         // 4 binary32 lanes
using vi = std::int32_t __attribute__((vector_size(16)));  // lane masks: -1 true, 0 false
static_assert(kKernelLanes == 4);

vf splat(float s) { return _mm_set1_ps(s); }
vi splati(std::int32_t s) { return vi{s, s, s, s}; }
vf sel(vi m, vf a, vf b) { return m ? a : b; }
bool any(vi m) { return _mm_movemask_ps(std::bit_cast<vf>(m)) != 0; }  // m: a mask (the sign bits)
bool anyBits(vi v) { return any(v != 0); }
bool all(vi m) { return _mm_movemask_ps(std::bit_cast<vf>(m)) == 0xf; }
vf sqrtv(vf x) { return _mm_sqrt_ps(x); }
vf absf(vf x) { return sel(x < 0.0f, -x, x); }
// |x| where only a comparison reads it: the sign bit cleared (absf gives -0 for -0 and keeps a NaN's sign;
// neither changes a comparison).
vf absCmp(vf x) { return std::bit_cast<vf>(std::bit_cast<vi>(x) & splati(INT32_MAX)); }
vf maxf(vf a, vf b) { return sel(a > b, a, b); }
vf minf(vf a, vf b) { return sel(a < b, a, b); }

// floor, exact (SSE2 has no roundps): truncation is exact below 2^23, where a negative remainder steps down
// one; the sign bit of x is kept (floor(-0) = -0; any other negative floor is negative anyway); larger
// values and NaN are their own floor.
vf floorv(vf x) {
  const vf t = _mm_cvtepi32_ps(_mm_cvttps_epi32(x));
  const vf f = sel(t > x, t - 1.0f, t);
  const vf signed_f = std::bit_cast<vf>(std::bit_cast<vi>(f) | (std::bit_cast<vi>(x) & splati(INT32_MIN)));
  return sel(absf(x) < 8388608.0f, signed_f, x);
}

struct V3 {
  vf x, y, z;
};

struct M3 {
  V3 c0, c1, c2;
};

vf dot3(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross3(const V3& a, const V3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 scale3(vf s, const V3& v) { return {s * v.x, s * v.y, s * v.z}; }
V3 add3(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 sub3(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 comb3(vf s, const V3& a, vf t, const V3& b) { return add3(scale3(s, a), scale3(t, b)); }
V3 mulMV(const M3& m, const V3& v) { return add3(add3(scale3(v.x, m.c0), scale3(v.y, m.c1)), scale3(v.z, m.c2)); }
V3 mulTV(const M3& m, const V3& v) { return {dot3(m.c0, v), dot3(m.c1, v), dot3(m.c2, v)}; }
M3 mulMM(const M3& a, const M3& b) { return {mulMV(a, b.c0), mulMV(a, b.c1), mulMV(a, b.c2)}; }

vf atan2f(vf y, vf x) {
  const vf ax = absf(x);
  const vf ay = absf(y);
  const vf mx = maxf(ax, ay);
  const vf mn = minf(ax, ay);
  const vf a = mn / mx;
  const vf s = a * a;
  vf r = (((-0.0464964749f * s + 0.15931422f) * s - 0.327622764f) * s) * a + a;
  r = sel(ay > ax, 1.57079637f - r, r);
  r = sel(x < 0.0f, VO_PI - r, r);
  r = sel(y < 0.0f, -r, r);
  return sel(mx == 0.0f, splat(0.0f), r);
}

vf wrapToNear(vf q, float ref) {
  const vf d = (ref - q) / VO_TWO_PI;
  const vf k = floorv(d + 0.5f);
  return q + k * VO_TWO_PI;
}

M3 dhRot(vf ct, vf st, float ca, float sa) {
  const vf zero = splat(0.0f);
  return {{ct, st, zero}, {-st * ca, ct * ca, splat(sa)}, {st * sa, -ct * sa, splat(ca)}};
}

struct ArmLanes {
  vf q[6], ct[6], st[6];
  vf cp, sp, cr, sr;
  M3 flange_r;
  V3 flange_p;
};

struct PartLanes {  // the scalar kernel's Box, one per lane
  V3 c, a0, a1, a2, e;
  V3 h;
  vf r;
};

class Lanes {
 public:
  Lanes(const float* data, const float* splats) : d_(data), s_(splats) {}

  // vobsSample of the samples (a[l], b): 1 in lane l where it is an obstacle.
  vi samples(const vf& a, float b) const {
    const V3 v = samplePoint(a, b);
    const vi inside = insideObstacle(v);
    ArmLanes st;
    const vi reached = solveArm(v, st) & ~inside;
    if (!any(reached)) return splati(-1);
    return ~reached | armCollides(st, ~reached);
  }

  vi solveArm(const V3& v, ArmLanes& st) const {
    const vi ok = solveTrocar(v, st);
    return ok & solveRobot(int(D(VO_BRANCH)), int(D(VO_BRANCH + 1)), int(D(VO_BRANCH + 2)), st);
  }

 private:
  float D(int k) const { return d_[k]; }                  // NOLINT(readability-identifier-naming): the kernel's DATA
  vf S(int k) const { return _mm_loadu_ps(s_ + 4 * k); }  // NOLINT(readability-identifier-naming): D(k) x 4
  V3 readV(int k) const { return {S(k), S(k + 1), S(k + 2)}; }
  M3 readM(int k) const { return {readV(k), readV(k + 3), readV(k + 6)}; }
  vi within(vf v, int k) const { return (v >= D(k)) & (v <= D(k + 1)); }

  V3 samplePoint(const vf& a, float b) const {
    const vf fa = a + 0.5f;
    const vf fb = splat(b + 0.5f);
    return add3(readV(VO_ORIGIN), add3(scale3(fa, readV(VO_DU)), scale3(fb, readV(VO_DV))));
  }

  vi insideObstacle(const V3& v) const;
  vi solveTrocar(const V3& v, ArmLanes& st) const;
  vi solveRobot(int sh, int el, int fl, ArmLanes& st) const;
  vi solveWrist(const M3& tr, const vf& c1, const vf& sn1, const vf& c23, const vf& s23, int fl, ArmLanes& st) const;
  vi jointValue(int j, vf c, vf s, ArmLanes& st) const;
  vi armCollides(const ArmLanes& st, vi hit) const;
  vi framePartsCollide(int f, const M3& r, const V3& p, vi hit) const;
  PartLanes partBox(int k, const M3& r, const V3& p) const;
  vi candidates(const PartLanes& mine, int k, vi hit) const;
  vi testCandidates(const PartLanes& mine, int k, vi cand, vi hit) const;

  const float* d_;
  const float* s_;  // kernelLaneSplats(data)
};

vi Lanes::insideObstacle(const V3& v) const {
  const int n = int(D(VO_COUNTS + 2));
  const int base = VO_LISTS + VO_PART_SIZE * int(D(VO_COUNTS));
  vi inside = splati(0);
  for (int i = 0; i < n; ++i) {
    const int k = base + VO_OBST_SIZE * i;
    const V3 d = sub3(v, readV(k + 1));
    if (D(k) < 0.5f) {
      const float r = D(k + 4);
      inside |= dot3(d, d) <= r * r;
    } else {
      const V3 l = mulTV(readM(k + 8), d);
      inside |= (absCmp(l.x) <= D(k + 5)) & (absCmp(l.y) <= D(k + 6)) & (absCmp(l.z) <= D(k + 7));
    }
  }
  return inside;
}

vi Lanes::solveTrocar(const V3& v, ArmLanes& st) const {
  const M3 r = readM(VO_TIP_R);
  const V3 port = readV(VO_PORT);
  const V3 d = sub3(v, port);
  V3 pa = cross3(r.c1, d);
  const vf pn = sqrtv(dot3(pa, pa));
  vi ok = pn > 1e-6f;
  pa = scale3(D(VO_TROCAR_SIGN) / pn, pa);
  const vf yc = dot3(pa, r.c2);
  const vf ys = -dot3(pa, r.c0);
  const vf yn = sqrtv(yc * yc + ys * ys);
  ok &= yn > 0.0f;
  const vf yaw = atan2f(ys, yc);
  const V3 u = comb3(yc / yn, r.c0, ys / yn, r.c2);
  const V3 l_point = sub3(v, scale3(S(VO_WRIST), u));
  const V3 shaft = sub3(l_point, port);
  const vf ins = sqrtv(dot3(shaft, shaft));
  ok &= (ins >= D(VO_INS_MIN)) & (ins <= D(VO_INS_MAX));
  const V3 s = scale3(1.0f / ins, shaft);
  const vf pitch_s = dot3(cross3(s, u), pa);
  const vf pitch_c = dot3(s, u);
  const vf pitch_h = sqrtv(pitch_s * pitch_s + pitch_c * pitch_c);
  ok &= pitch_h > 0.0f;
  const vf pitch = atan2f(pitch_s, pitch_c);
  st.cp = pitch_c / pitch_h;
  st.sp = pitch_s / pitch_h;
  const vf rho = sqrtv(s.x * s.x + s.y * s.y);
  ok &= rho > 1e-6f;
  const vf ca = s.x / rho;
  const vf sa = s.y / rho;
  const M3 ref{{ca * s.z, sa * s.z, -rho}, {-sa, ca, splat(0.0f)}, s};
  const vf roll_s = dot3(cross3(ref.c1, pa), s);
  const vf roll_c = dot3(ref.c1, pa);
  const vf roll_h = sqrtv(roll_s * roll_s + roll_c * roll_c);
  ok &= roll_h > 0.0f;
  const vf roll_total = atan2f(roll_s, roll_c);
  const bool robot_roll = D(VO_ROBOT_ROLL) > 0.5f;
  const vf cf = robot_roll ? roll_c / roll_h : splat(1.0f);
  const vf sf = robot_roll ? roll_s / roll_h : splat(0.0f);
  const vf roll = robot_roll ? splat(0.0f) : roll_total;
  st.cr = robot_roll ? splat(1.0f) : roll_c / roll_h;
  st.sr = robot_roll ? splat(0.0f) : roll_s / roll_h;
  ok &= within(yaw, VO_YAW) & within(pitch, VO_PITCH) & within(roll, VO_ROLL);
  const vf zero = splat(0.0f);
  const M3 rz{{cf, sf, zero}, {-sf, cf, zero}, {zero, zero, splat(1.0f)}};
  st.flange_r = mulMM(mulMM(ref, rz), readM(VO_TILT_T));
  st.flange_p = sub3(l_point, scale3(S(VO_SHAFT), s));
  return ok;
}

vi Lanes::jointValue(int j, vf c, vf s, ArmLanes& st) const {
  const int k = VO_DH + 9 * j;
  const vf theta = atan2f(s, c);
  const vf q = wrapToNear((theta - D(k + 5)) * D(k + 4), D(k + 8));
  st.q[j] = q;
  st.ct[j] = c;
  st.st[j] = s;
  return (q >= D(k + 6)) & (q <= D(k + 7));
}

vi Lanes::solveRobot(int sh, int el, int fl, ArmLanes& st) const {
  const M3 rr = readM(VO_ROBOT_FROM_BASIS);
  const V3 rt = readV(VO_ROBOT_FROM_BASIS + 9);
  const M3 tr = mulMM(rr, st.flange_r);
  const V3 tp = add3(mulMV(rr, st.flange_p), rt);
  const int k = VO_IK;
  const float s1 = D(k), d1 = D(k + 4), a1 = D(k + 5), a2 = D(k + 6), d6 = D(k + 7), lat = D(k + 8);
  const float fa = D(k + 9), cphi = D(k + 10), sphi = D(k + 11);
  const V3 z5 = mulMV(tr, readV(k + 12));
  const V3 w = sub3(tp, scale3(splat(d6), z5));
  const vf r2 = w.x * w.x + w.y * w.y;
  const vf rho2 = r2 - lat * lat;
  vi ok = (rho2 >= 0.0f) & (r2 > 1e-6f);
  vf rho = sqrtv(rho2);
  if (sh == 1) rho = -rho;
  const vf c1 = (w.x * rho - s1 * lat * w.y) / r2;
  const vf sn1 = (w.y * rho + s1 * lat * w.x) / r2;
  const vf px = rho - a1;
  const vf py = s1 * (w.z - d1);
  const vf ce = (px * px + py * py - a2 * a2 - fa * fa) / (2.0f * a2 * fa);
  ok &= ~((ce > 1.0f) | (ce < -1.0f));
  vf se = sqrtv(1.0f - ce * ce);
  if (el == 1) se = -se;
  const vf c3 = ce * cphi + se * sphi;
  const vf s3 = se * cphi - ce * sphi;
  const vf bx = a2 + fa * ce;
  const vf by = fa * se;
  const vf nb = sqrtv((bx * bx + by * by) * (px * px + py * py));
  ok &= nb > 0.0f;
  const vf c2 = (bx * px + by * py) / nb;
  const vf s2 = (bx * py - by * px) / nb;
  ok &= jointValue(0, c1, sn1, st) & jointValue(1, c2, s2, st) & jointValue(2, c3, s3, st);
  const vf c23 = c2 * c3 - s2 * s3;
  const vf s23 = s2 * c3 + c2 * s3;
  return ok & solveWrist(tr, c1, sn1, c23, s23, fl, st);
}

// The wrist half of solveRobot (from R_03 on).
vi Lanes::solveWrist(const M3& tr, const vf& c1, const vf& sn1, const vf& c23, const vf& s23, int fl,
                     ArmLanes& st) const {
  const int d0 = VO_DH;
  const float s4 = D(VO_IK + 2), s5 = D(VO_IK + 3);
  const M3 r03 = mulMM(dhRot(c1, sn1, D(d0), D(d0 + 1)), dhRot(c23, s23, D(d0 + 18), D(d0 + 19)));
  const float ca6 = D(d0 + 45);
  const float sa6 = D(d0 + 46);
  const vf zero = splat(0.0f);
  const M3 ra6{{splat(1.0f), zero, zero}, {zero, splat(ca6), splat(-sa6)}, {zero, splat(sa6), splat(ca6)}};
  const M3 rt3 = mulMM(tr, ra6);
  const M3 m{mulTV(r03, rt3.c0), mulTV(r03, rt3.c1), mulTV(r03, rt3.c2)};
  const vf sin5 = sqrtv(m.c2.x * m.c2.x + m.c2.y * m.c2.y);
  vi ok = sin5 > 1e-6f;
  vf c4 = s5 * m.c2.x / sin5;
  vf sn4 = s5 * m.c2.y / sin5;
  const vf c5 = -s4 * s5 * m.c2.z;
  vf sn5 = sin5;
  const M3 r45 = mulMM(dhRot(c4, sn4, D(d0 + 27), D(d0 + 28)), dhRot(c5, sn5, D(d0 + 36), D(d0 + 37)));
  const V3 n0 = mulTV(r45, m.c0);
  const vf hn = sqrtv(n0.x * n0.x + n0.y * n0.y);
  ok &= hn > 0.0f;
  vf c6 = n0.x / hn;
  vf sn6 = n0.y / hn;
  if (fl == 1) {
    c4 = -c4;
    sn4 = -sn4;
    sn5 = -sn5;
    c6 = -c6;
    sn6 = -sn6;
  }
  return ok & jointValue(3, c4, sn4, st) & jointValue(4, c5, sn5, st) & jointValue(5, c6, sn6, st);
}

// The part record at k (the kernel's texels: (column 0, t.x), (column 1, t.y), (column 2, t.z), (half, radius)).
PartLanes Lanes::partBox(int k, const M3& r, const V3& p) const {
  const M3 br = mulMM(r, M3{readV(k), readV(k + 4), readV(k + 8)});
  PartLanes mine;
  mine.c = add3(mulMV(r, V3{S(k + 3), S(k + 7), S(k + 11)}), p);
  mine.a0 = br.c0;
  mine.a1 = br.c1;
  mine.a2 = br.c2;
  mine.h = readV(k + 12);
  mine.r = S(k + 15);
  const V3& h = mine.h;
  mine.e.x = absf(mine.a0.x) * h.x + absf(mine.a1.x) * h.y + absf(mine.a2.x) * h.z;
  mine.e.y = absf(mine.a0.y) * h.x + absf(mine.a1.y) * h.y + absf(mine.a2.y) * h.z;
  mine.e.z = absf(mine.a0.z) * h.x + absf(mine.a1.z) * h.y + absf(mine.a2.z) * h.z;
  return mine;
}

// Stage 1 of framePartsCollide for part record k: each lane's candidate mask (the AABB tests).
vi Lanes::candidates(const PartLanes& mine, int k, vi hit) const {
  const float tol = D(VO_TOL);
  const int m = int(D(k + 17));
  int e = int(D(k + 16));
  vi cand = splati(0);
  std::uint32_t bit = 1u;
  for (int n = 0; n < m; ++n) {  // aabbsApart(mine, entry centre, entry half extents, tol)
    const V3 d = sub3(readV(e), mine.c);
    const vi apart = (absCmp(d.x) > mine.e.x + S(e + 3) + tol) | (absCmp(d.y) > mine.e.y + S(e + 4) + tol) |
                     (absCmp(d.z) > mine.e.z + S(e + 5) + tol);
    cand |= ~hit & ~apart & splati(static_cast<std::int32_t>(bit));
    bit = bit << 1;
    e = e + VO_ENTRY_SIZE;
  }
  return cand;
}

// Stage 2: the scalar kernel's separating-axis test of each lane's candidates, lowest bit first, until one
// overlaps (the order does not change whether any does).
vi Lanes::testCandidates(const PartLanes& mine, int k, vi cand, vi hit) const {
  const float tol = D(VO_TOL);
  const int entries = int(D(k + 16));
  glsl::Kernel scalar{d_};
  for (int l = 0; l < kKernelLanes; ++l) {
    auto c = static_cast<std::uint32_t>(cand[l]);
    if (c == 0u || hit[l]) continue;
    glsl::Kernel::Box b;
    b.c = glsl::vec3(mine.c.x[l], mine.c.y[l], mine.c.z[l]);
    b.a0 = glsl::vec3(mine.a0.x[l], mine.a0.y[l], mine.a0.z[l]);
    b.a1 = glsl::vec3(mine.a1.x[l], mine.a1.y[l], mine.a1.z[l]);
    b.a2 = glsl::vec3(mine.a2.x[l], mine.a2.y[l], mine.a2.z[l]);
    b.h = glsl::vec3(mine.h.x[l], mine.h.y[l], mine.h.z[l]);
    b.r = mine.r[l];
    b.e = glsl::vec3(mine.e.x[l], mine.e.y[l], mine.e.z[l]);
    bool lane_hit = false;
    while (c != 0u && !lane_hit) {
      const int n = std::countr_zero(c);
      c = c & (c - 1u);
      lane_hit = scalar.boxesOverlap(b, scalar.readEntry(entries + VO_ENTRY_SIZE * n), tol);
    }
    if (lane_hit) hit[l] = -1;
  }
  return hit;
}

vi Lanes::framePartsCollide(int f, const M3& r, const V3& p, vi hit) const {
  const int parts_end = int(D(VO_FRAME_PARTS + f + 1));
  for (int i = int(D(VO_FRAME_PARTS + f)); i < parts_end; ++i) {
    if (all(hit)) return hit;  // every lane has its answer
    const int k = VO_LISTS + VO_PART_SIZE * i;
    const PartLanes mine = partBox(k, r, p);
    const vi cand = candidates(mine, k, hit);
    if (anyBits(cand)) hit = testCandidates(mine, k, cand, hit);
  }
  return hit;
}

// armCollides: `hit` comes in true in the lanes that need no answer, goes out true where the arm collides.
vi Lanes::armCollides(const ArmLanes& st, vi hit) const {
  M3 r = readM(VO_BASIS_FROM_CHAIN);
  V3 p = readV(VO_BASIS_FROM_CHAIN + 9);
  hit = framePartsCollide(0, r, p, hit);
  for (int i = 0; i < 6; ++i) {
    const int k = VO_DH + 9 * i;
    const V3 x = comb3(st.ct[i], r.c0, st.st[i], r.c1);
    const V3 y = sub3(scale3(st.ct[i], r.c1), scale3(st.st[i], r.c0));
    const V3 z = r.c2;
    p = add3(p, comb3(S(k + 3), z, S(k + 2), x));
    r.c0 = x;
    r.c1 = comb3(S(k), y, S(k + 1), z);
    r.c2 = sub3(scale3(S(k), z), scale3(S(k + 1), y));
    hit = framePartsCollide(i + 1, r, p, hit);
  }
  r = mulMM(r, readM(VO_TILT));
  const V3 ix = comb3(st.cr, r.c0, st.sr, r.c1);
  const V3 iy = sub3(scale3(st.cr, r.c1), scale3(st.sr, r.c0));
  r.c0 = ix;
  r.c1 = iy;
  hit = framePartsCollide(7, r, p, hit);
  p = add3(p, scale3(S(VO_SHAFT), r.c2));
  M3 w;
  w.c0 = comb3(st.cp, r.c2, st.sp, r.c0);
  w.c1 = sub3(scale3(st.cp, r.c0), scale3(st.sp, r.c2));
  w.c2 = r.c1;
  return framePartsCollide(8, w, p, hit);
}

vf laneColumns(int a0, int n) {  // columns a0 .. a0 + 3, the ones past the row repeating its last
  vf a;
  for (int l = 0; l < kKernelLanes; ++l) a[l] = static_cast<float>(std::min(a0 + l, n - 1));
  return a;
}

}  // namespace

void kernelRow(const float* data, const float* splats, int b, int n, std::uint8_t* row) {
  const Lanes lanes(data, splats);
  for (int a0 = 0; a0 < n; a0 += kKernelLanes) {
    const vi hit = lanes.samples(laneColumns(a0, n), static_cast<float>(b));
    for (int l = 0; l < kKernelLanes && a0 + l < n; ++l) row[a0 + l] = hit[l] ? 1 : 0;
  }
}

std::array<KernelArm, kKernelLanes> kernelSolveArmLanes(const std::vector<float>& data,
                                                        const std::array<std::array<float, 3>, kKernelLanes>& v) {
  V3 p;
  for (int l = 0; l < kKernelLanes; ++l) {
    p.x[l] = v[static_cast<std::size_t>(l)][0];
    p.y[l] = v[static_cast<std::size_t>(l)][1];
    p.z[l] = v[static_cast<std::size_t>(l)][2];
  }
  ArmLanes st;
  const std::vector<float> splats = kernelLaneSplats(data);
  const vi ok = Lanes(data.data(), splats.data()).solveArm(p, st);
  std::array<KernelArm, kKernelLanes> out;
  for (int l = 0; l < kKernelLanes; ++l) {
    KernelArm& arm = out[static_cast<std::size_t>(l)];
    arm.ok = ok[l] != 0;
    for (int j = 0; j < 6; ++j) arm.q[static_cast<std::size_t>(j)] = st.q[j][l];
  }
  return out;
}

#else  // no SSE2: the scalar kernel, sample by sample (the same answers)

void kernelRow(const float* data, const float* /*splats*/, int b, int n, std::uint8_t* row) {
  for (int a = 0; a < n; ++a) row[a] = static_cast<std::uint8_t>(kernelSample(data, a, b));
}

std::array<KernelArm, kKernelLanes> kernelSolveArmLanes(const std::vector<float>& data,
                                                        const std::array<std::array<float, 3>, kKernelLanes>& v) {
  std::array<KernelArm, kKernelLanes> out;
  for (std::size_t l = 0; l < out.size(); ++l)
    out[l] = kernelSolveArm(data.data(), v[l], static_cast<int>(data[VO_BRANCH]), static_cast<int>(data[VO_BRANCH + 1]),
                            static_cast<int>(data[VO_BRANCH + 2]));
  return out;
}

#endif

}  // namespace aramis::fluid::detail
