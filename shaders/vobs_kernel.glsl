// Virtual-obstacle kernel (thesis 5.7.5, docs/fluid.md): one sub-cell sample of the fluid grid -> trocar IK,
// robot IK on a fixed branch, forward kinematics of the arm's collision boxes and OBB separating-axis tests
// against the other arms and the fixed scene (the pairs SetupCollisionModel's rules select; self collision
// of the moving arm is left to the full check of the instantiated skill); scene obstacles by containment.
//
// This one file is both GLSL 4.50 (the fragment shader of the OSMesa back end prepends the GLSL prelude) and
// C++ (src/fluid/vobs_glsl_kernel.hpp includes it inside a struct with a C++ prelude; the CPU back end runs
// src/fluid/vobs_cpu_lanes.cpp, which mirrors it function by function in SSE lanes). Both preludes define
//   P            "precise" in GLSL (no fused or reassociated arithmetic), empty in C++
//   INOUT(T)     an in/out parameter ("inout T" / "T&")
//   DATA(k)      float k of the problem buffer (a uniform block / a std::vector<float>)
//   FETCH4(k)    floats k .. k + 3 of the same buffer as a vec4, k a multiple of 4 (a texel of a buffer
//                texture over the same memory / four DATA reads): for reads at offsets that come from loop
//                variables or the buffer, which llvmpipe gathers lane by lane, one float at a time, from
//                the uniform block but one texel at a time from a texture
//   vec3         GLSL's vec3 / a float struct with the same component-wise operators
//   VO_SEPARATES(c)  the separating-axis test's early return in C++; in GLSL a flag, so that the control flow
//                stays uniform over a SIMD group (the answer is the same: only the amount of work differs)
// and nothing else is used but + - * / sqrt floor and comparisons, all correctly rounded IEEE binary32 in both
// (llvmpipe and x86-64 SSE, C++ compiled with -ffp-contract=off), in the same order: the maps are equal bit
// for bit. Keep it that way: no built-in trigonometry, dot, normalize, length, min/max of vectors, fma.
//
// Problem buffer layout (offsets in floats; written by VirtualObstacleProblem, src/fluid/virtual_obstacles.cpp):
#define VO_ORIGIN 0      // sample (0, 0) corner of the grid (vec3); sample (a, b) = O + (a + .5) dU + (b + .5) dV
#define VO_DU 3
#define VO_DV 6
#define VO_TIP_R 9       // tip orientation: columns x_V, y_V, z_V (9)
#define VO_PORT 18
#define VO_SHAFT 21      // l
#define VO_WRIST 22      // w
#define VO_INS_MIN 23
#define VO_INS_MAX 24
#define VO_YAW 25        // min, max
#define VO_PITCH 27
#define VO_ROLL 29
#define VO_TROCAR_SIGN 31
#define VO_ROBOT_ROLL 32
#define VO_TILT_T 33     // (F_R_I)^T columns (9)
#define VO_TILT 42       // F_R_I columns (9)
#define VO_ROBOT_FROM_BASIS 51  // chain-base_T_basis: rotation columns (9), translation (3)
#define VO_BASIS_FROM_CHAIN 63  // basis_T_chain-base: rotation columns (9), translation (3)
#define VO_DH 75         // 6 joints x 9: cos alpha, sin alpha, a, d, sign, offset, q min, q max, q reference
#define VO_IK 129        // s1, s3, s4, s5, d1, a1, a2, d6, lateral, forearm, cos phi_v, sin phi_v, c6 (3)
#define VO_BRANCH 144    // shoulder (0/1), elbow (0/1), wrist flip (0/1)
#define VO_TOL 147       // SAT touch tolerance (mm)
#define VO_COUNTS 148    // part records, entries (listed pairs), obstacles
#define VO_FRAME_PARTS 151  // first part record of each of the 9 frames, then the record count (10): records
                            // are sorted by frame so that the frames are built in one loop without arrays
#define VO_LISTS 164     // (a multiple of 4) then, in this order, the records read by FETCH4 at multiples of 4:
#define VO_PART_SIZE 20  //   part records: (rotation column 0, translation x), (column 1, y), (column 2, z),
                         //   (half (3), bounding radius), (offset of its entry list, number of entries (1 to
                         //   32: a part with more is listed as several records), frame, 0)
#define VO_ENTRY_SIZE 20 //   entry lists, per part record: the other box (basis frame) as (centre, AABB half
                         //   extent x), (AABB half extents y, z, the box's index among the other boxes,
                         //   bounding radius), (axis 0, half x), (axis 1, half y), (axis 2, half z): stage 1
                         //   reads the first two texels, stage 2 the box (a copy per listed pair)
#define VO_OBST_SIZE 17  //   obstacles: type (0 sphere, 1 box), centre (3), radius, half (3), rotation columns (9)
#define VO_MAX_RECORDS 32  // part records at most (stage 2 keeps one bit per record with candidates)
#define VO_PI 3.14159265f
#define VO_TWO_PI 6.28318531f

struct M3 {
  vec3 c0;
  vec3 c1;
  vec3 c2;
};

struct Box {
  vec3 c;
  vec3 a0;
  vec3 a1;
  vec3 a2;
  vec3 h;
  float r;  // bounding-sphere radius (>= |h|)
  vec3 e;   // half extents of the axis-aligned box around it
};

float absf(float x) { return x < 0.0f ? -x : x; }
float maxf(float a, float b) { return a > b ? a : b; }
float minf(float a, float b) { return a < b ? a : b; }

float dot3(vec3 a, vec3 b) {
  P float r = a.x * b.x + a.y * b.y + a.z * b.z;
  return r;
}

vec3 cross3(vec3 a, vec3 b) {
  P float x = a.y * b.z - a.z * b.y;
  P float y = a.z * b.x - a.x * b.z;
  P float z = a.x * b.y - a.y * b.x;
  return vec3(x, y, z);
}

vec3 scale3(float s, vec3 v) {
  P float x = s * v.x;
  P float y = s * v.y;
  P float z = s * v.z;
  return vec3(x, y, z);
}

vec3 add3(vec3 a, vec3 b) {
  P float x = a.x + b.x;
  P float y = a.y + b.y;
  P float z = a.z + b.z;
  return vec3(x, y, z);
}

vec3 sub3(vec3 a, vec3 b) {
  P float x = a.x - b.x;
  P float y = a.y - b.y;
  P float z = a.z - b.z;
  return vec3(x, y, z);
}

// s * a + t * b
vec3 comb3(float s, vec3 a, float t, vec3 b) { return add3(scale3(s, a), scale3(t, b)); }

vec3 mulMV(M3 m, vec3 v) { return add3(add3(scale3(v.x, m.c0), scale3(v.y, m.c1)), scale3(v.z, m.c2)); }
vec3 mulTV(M3 m, vec3 v) { return vec3(dot3(m.c0, v), dot3(m.c1, v), dot3(m.c2, v)); }

M3 mulMM(M3 a, M3 b) {
  M3 r;
  r.c0 = mulMV(a, b.c0);
  r.c1 = mulMV(a, b.c1);
  r.c2 = mulMV(a, b.c2);
  return r;
}

vec3 readV(int k) { return vec3(DATA(k), DATA(k + 1), DATA(k + 2)); }

M3 readM(int k) {
  M3 r;
  r.c0 = readV(k);
  r.c1 = readV(k + 3);
  r.c2 = readV(k + 6);
  return r;
}

// atan2 from + - * / only (|error| < 1.2e-5 rad): octant reduction and a minimax polynomial of atan on [0, 1].
float atan2f(float y, float x) {
  P float ax = absf(x);
  P float ay = absf(y);
  P float mx = maxf(ax, ay);
  P float mn = minf(ax, ay);
  if (mx == 0.0f) return 0.0f;
  P float a = mn / mx;
  P float s = a * a;
  P float r = (((-0.0464964749f * s + 0.15931422f) * s - 0.327622764f) * s) * a + a;
  if (ay > ax) r = 1.57079637f - r;
  if (x < 0.0f) r = VO_PI - r;
  if (y < 0.0f) r = -r;
  return r;
}

float wrapToNear(float q, float ref) {
  // q + 2 pi k nearest to ref (floor is exact in both languages)
  P float d = (ref - q) / VO_TWO_PI;
  P float k = floor(d + 0.5f);
  P float r = q + k * VO_TWO_PI;
  return r;
}

bool within(float v, int k) { return v >= DATA(k) && v <= DATA(k + 1); }

// Standard DH rotation columns of (theta, alpha) given as cos/sin pairs.
M3 dhRot(float ct, float st, float ca, float sa) {
  M3 r;
  r.c0 = vec3(ct, st, 0.0f);
  P float m0 = -st * ca;
  P float m1 = ct * ca;
  P float m2 = st * sa;
  P float m3 = -ct * sa;
  r.c1 = vec3(m0, m1, sa);
  r.c2 = vec3(m2, m3, ca);
  return r;
}

struct ArmState {
  float q[6];
  float ct[6];
  float st[6];
  float yaw;
  float pitch;
  float roll;
  float cp;  // cos, sin of the pitch and of the instrument roll
  float sp;
  float cr;
  float sr;
  M3 flange_r;  // basis frame
  vec3 flange_p;
};

// Trocar kinematics (thesis 3.3.4, trocar.cpp) for the tip at v with the scene orientation; false when the
// pose is degenerate, the insertion out of range or an instrument joint out of its limits.
bool solveTrocar(vec3 v, INOUT(ArmState) st) {
  M3 r = readM(VO_TIP_R);
  vec3 port = readV(VO_PORT);
  vec3 d = sub3(v, port);
  vec3 pa = cross3(r.c1, d);
  P float pn = sqrt(dot3(pa, pa));
  if (!(pn > 1e-6f)) return false;
  pa = scale3(DATA(VO_TROCAR_SIGN) / pn, pa);
  P float yc = dot3(pa, r.c2);
  P float ys = -dot3(pa, r.c0);
  P float yn = sqrt(yc * yc + ys * ys);
  if (!(yn > 0.0f)) return false;
  st.yaw = atan2f(ys, yc);
  vec3 u = comb3(yc / yn, r.c0, ys / yn, r.c2);  // wrist link direction L -> V
  vec3 l_point = sub3(v, scale3(DATA(VO_WRIST), u));
  vec3 shaft = sub3(l_point, port);
  P float ins = sqrt(dot3(shaft, shaft));
  if (!(ins >= DATA(VO_INS_MIN) && ins <= DATA(VO_INS_MAX))) return false;
  vec3 s = scale3(1.0f / ins, shaft);
  P float pitch_s = dot3(cross3(s, u), pa);
  P float pitch_c = dot3(s, u);
  P float pitch_h = sqrt(pitch_s * pitch_s + pitch_c * pitch_c);
  if (!(pitch_h > 0.0f)) return false;
  st.pitch = atan2f(pitch_s, pitch_c);
  st.cp = pitch_c / pitch_h;
  st.sp = pitch_s / pitch_h;
  // roll reference Rz(alpha) Ry(beta) of the shaft axis (Z-Y-Z Euler angles with gamma_F = 0)
  P float rho = sqrt(s.x * s.x + s.y * s.y);
  if (!(rho > 1e-6f)) return false;
  P float ca = s.x / rho;
  P float sa = s.y / rho;
  M3 ref;
  P float r00 = ca * s.z;
  P float r01 = sa * s.z;
  P float nrho = -rho;
  P float nsa = -sa;
  ref.c0 = vec3(r00, r01, nrho);
  ref.c1 = vec3(nsa, ca, 0.0f);
  ref.c2 = s;
  P float roll_s = dot3(cross3(ref.c1, pa), s);
  P float roll_c = dot3(ref.c1, pa);
  P float roll_h = sqrt(roll_s * roll_s + roll_c * roll_c);
  if (!(roll_h > 0.0f)) return false;
  P float roll_total = atan2f(roll_s, roll_c);
  bool robot_roll = DATA(VO_ROBOT_ROLL) > 0.5f;
  // The robot's share of the roll turns the flange; the instrument roll joint turns the rest.
  P float cf = robot_roll ? roll_c / roll_h : 1.0f;
  P float sf = robot_roll ? roll_s / roll_h : 0.0f;
  st.roll = robot_roll ? 0.0f : roll_total;
  st.cr = robot_roll ? 1.0f : roll_c / roll_h;
  st.sr = robot_roll ? 0.0f : roll_s / roll_h;
  if (!within(st.yaw, VO_YAW) || !within(st.pitch, VO_PITCH) || !within(st.roll, VO_ROLL)) return false;
  // flange rotation: reference * Rz(robot share) * tilt^T
  M3 rz;
  P float nsf = -sf;
  rz.c0 = vec3(cf, sf, 0.0f);
  rz.c1 = vec3(nsf, cf, 0.0f);
  rz.c2 = vec3(0.0f, 0.0f, 1.0f);
  st.flange_r = mulMM(mulMM(ref, rz), readM(VO_TILT_T));
  st.flange_p = sub3(l_point, scale3(DATA(VO_SHAFT), s));
  return true;
}

// Joint value of DH angle (c, s) for joint j, shifted by whole turns next to the reference, within limits.
bool jointValue(int j, float c, float s, INOUT(ArmState) st) {
  int k = VO_DH + 9 * j;
  P float theta = atan2f(s, c);
  P float q = (theta - DATA(k + 5)) * DATA(k + 4);
  q = wrapToNear(q, DATA(k + 8));
  st.q[j] = q;
  st.ct[j] = c;
  st.st[j] = s;
  return q >= DATA(k + 6) && q <= DATA(k + 7);
}

// Closed-form spherical-wrist IK (robot_ik.cpp) on one branch: shoulder sh, elbow el, wrist flip fl.
bool solveRobot(int sh, int el, int fl, INOUT(ArmState) st) {
  M3 rr = readM(VO_ROBOT_FROM_BASIS);
  vec3 rt = readV(VO_ROBOT_FROM_BASIS + 9);
  M3 tr = mulMM(rr, st.flange_r);
  vec3 tp = add3(mulMV(rr, st.flange_p), rt);
  int k = VO_IK;
  P float s1 = DATA(k);
  P float s4 = DATA(k + 2);
  P float s5 = DATA(k + 3);
  P float d1 = DATA(k + 4);
  P float a1 = DATA(k + 5);
  P float a2 = DATA(k + 6);
  P float d6 = DATA(k + 7);
  P float lat = DATA(k + 8);
  P float fa = DATA(k + 9);
  P float cphi = DATA(k + 10);
  P float sphi = DATA(k + 11);
  vec3 z5 = mulMV(tr, readV(k + 12));
  vec3 w = sub3(tp, scale3(d6, z5));
  P float r2 = w.x * w.x + w.y * w.y;
  P float rho2 = r2 - lat * lat;
  if (!(rho2 >= 0.0f) || !(r2 > 1e-6f)) return false;
  P float rho = sqrt(rho2);
  if (sh == 1) rho = -rho;
  P float c1 = (w.x * rho - s1 * lat * w.y) / r2;
  P float sn1 = (w.y * rho + s1 * lat * w.x) / r2;
  P float px = rho - a1;
  P float py = s1 * (w.z - d1);
  P float ce = (px * px + py * py - a2 * a2 - fa * fa) / (2.0f * a2 * fa);
  if (ce > 1.0f || ce < -1.0f) return false;
  P float se = sqrt(1.0f - ce * ce);
  if (el == 1) se = -se;
  // theta3 = e - phi_v
  P float c3 = ce * cphi + se * sphi;
  P float s3 = se * cphi - ce * sphi;
  // theta2 = angle from b to p, b = (a2 + fa ce, fa se)
  P float bx = a2 + fa * ce;
  P float by = fa * se;
  P float nb = sqrt((bx * bx + by * by) * (px * px + py * py));
  if (!(nb > 0.0f)) return false;
  P float c2 = (bx * px + by * py) / nb;
  P float s2 = (bx * py - by * px) / nb;
  if (!jointValue(0, c1, sn1, st) || !jointValue(1, c2, s2, st) || !jointValue(2, c3, s3, st)) return false;
  // wrist: R_03 = dh(theta1, alpha1) dh(theta2 + theta3, alpha3)
  P float c23 = c2 * c3 - s2 * s3;
  P float s23 = s2 * c3 + c2 * s3;
  int d0 = VO_DH;
  M3 r03 = mulMM(dhRot(c1, sn1, DATA(d0), DATA(d0 + 1)), dhRot(c23, s23, DATA(d0 + 18), DATA(d0 + 19)));
  // m = R03^T R Rx(alpha6)^T; Rx(alpha6)^T has columns (1,0,0), (0, c6, -s6), (0, s6, c6)
  P float ca6 = DATA(d0 + 45);
  P float sa6 = DATA(d0 + 46);
  P float nsa6 = -sa6;
  M3 ra6;
  ra6.c0 = vec3(1.0f, 0.0f, 0.0f);
  ra6.c1 = vec3(0.0f, ca6, nsa6);
  ra6.c2 = vec3(0.0f, sa6, ca6);
  M3 rt3 = mulMM(tr, ra6);
  M3 m;
  m.c0 = mulTV(r03, rt3.c0);
  m.c1 = mulTV(r03, rt3.c1);
  m.c2 = mulTV(r03, rt3.c2);
  P float sin5 = sqrt(m.c2.x * m.c2.x + m.c2.y * m.c2.y);
  if (!(sin5 > 1e-6f)) return false;  // wrist singular: counted as unreachable
  P float c4 = s5 * m.c2.x / sin5;
  P float sn4 = s5 * m.c2.y / sin5;
  P float c5 = -s4 * s5 * m.c2.z;
  P float sn5 = sin5;
  M3 r45 = mulMM(dhRot(c4, sn4, DATA(d0 + 27), DATA(d0 + 28)), dhRot(c5, sn5, DATA(d0 + 36), DATA(d0 + 37)));
  vec3 n0 = mulTV(r45, m.c0);
  P float hn = sqrt(n0.x * n0.x + n0.y * n0.y);
  if (!(hn > 0.0f)) return false;
  P float c6 = n0.x / hn;
  P float sn6 = n0.y / hn;
  if (fl == 1) {
    c4 = -c4;
    sn4 = -sn4;
    sn5 = -sn5;
    c6 = -c6;
    sn6 = -sn6;
  }
  return jointValue(3, c4, sn4, st) && jointValue(4, c5, sn5, st) && jointValue(5, c6, sn6, st);
}

vec3 aabbHalf(Box b) {
  P float x = absf(b.a0.x) * b.h.x + absf(b.a1.x) * b.h.y + absf(b.a2.x) * b.h.z;
  P float y = absf(b.a0.y) * b.h.x + absf(b.a1.y) * b.h.y + absf(b.a2.y) * b.h.z;
  P float z = absf(b.a0.z) * b.h.x + absf(b.a1.z) * b.h.y + absf(b.a2.z) * b.h.z;
  return vec3(x, y, z);
}

// Axis-aligned boxes around a and around the box at centre c with half extents e apart by more than tol on
// some axis (conservative early out).
bool aabbsApart(Box a, vec3 c, vec3 e, float tol) {
  vec3 d = sub3(c, a.c);
  return absf(d.x) > a.e.x + e.x + tol || absf(d.y) > a.e.y + e.y + tol || absf(d.z) > a.e.z + e.z + tol;
}

vec3 xyz(vec4 t) { return vec3(t.x, t.y, t.z); }

// The other box of the entry at k (a multiple of 4): five texels.
Box readEntry(int k) {
  vec4 t0 = FETCH4(k);
  vec4 t1 = FETCH4(k + 4);
  vec4 t2 = FETCH4(k + 8);
  vec4 t3 = FETCH4(k + 12);
  vec4 t4 = FETCH4(k + 16);
  Box b;
  b.c = xyz(t0);
  b.e = vec3(t0.w, t1.x, t1.y);
  b.r = t1.w;
  b.a0 = xyz(t2);
  b.a1 = xyz(t3);
  b.a2 = xyz(t4);
  b.h = vec3(t2.w, t3.w, t4.w);
  return b;
}

// Separating-axis test of two closed boxes (15 axes); true when no axis separates them by more than tol.
// Written out without arrays or loops (constant indices: the shader keeps everything in registers);
// VO_SEPARATES(s) is the early return of the C++ instance and a masked flag in GLSL (a SIMD group of
// fragments rarely separates on the same axis, so the shader tests all 15: the same answer).
bool boxesOverlap(Box a, Box b, float tol) {
  bool apart = false;
  vec3 d = sub3(b.c, a.c);
  P float t0 = dot3(d, a.a0);
  P float t1 = dot3(d, a.a1);
  P float t2 = dot3(d, a.a2);
  P float r00 = dot3(a.a0, b.a0);
  P float r01 = dot3(a.a0, b.a1);
  P float r02 = dot3(a.a0, b.a2);
  P float r10 = dot3(a.a1, b.a0);
  P float r11 = dot3(a.a1, b.a1);
  P float r12 = dot3(a.a1, b.a2);
  P float r20 = dot3(a.a2, b.a0);
  P float r21 = dot3(a.a2, b.a1);
  P float r22 = dot3(a.a2, b.a2);
  P float m00 = absf(r00) + 1e-6f;
  P float m01 = absf(r01) + 1e-6f;
  P float m02 = absf(r02) + 1e-6f;
  P float m10 = absf(r10) + 1e-6f;
  P float m11 = absf(r11) + 1e-6f;
  P float m12 = absf(r12) + 1e-6f;
  P float m20 = absf(r20) + 1e-6f;
  P float m21 = absf(r21) + 1e-6f;
  P float m22 = absf(r22) + 1e-6f;
  P float rb0 = b.h.x * m00 + b.h.y * m01 + b.h.z * m02;
  P float s0 = a.h.x + rb0 + tol;
  VO_SEPARATES(absf(t0) > s0)
  P float rb1 = b.h.x * m10 + b.h.y * m11 + b.h.z * m12;
  P float s1 = a.h.y + rb1 + tol;
  VO_SEPARATES(absf(t1) > s1)
  P float rb2 = b.h.x * m20 + b.h.y * m21 + b.h.z * m22;
  P float s2 = a.h.z + rb2 + tol;
  VO_SEPARATES(absf(t2) > s2)
  if (!apart) {  // (llvmpipe runs both sides of an if, masked: in GLSL this only groups the code)
  P float ra0 = a.h.x * m00 + a.h.y * m10 + a.h.z * m20;
  P float u0 = t0 * r00 + t1 * r10 + t2 * r20;
  P float s3 = ra0 + b.h.x + tol;
  VO_SEPARATES(absf(u0) > s3)
  P float ra1 = a.h.x * m01 + a.h.y * m11 + a.h.z * m21;
  P float u1 = t0 * r01 + t1 * r11 + t2 * r21;
  P float s4 = ra1 + b.h.y + tol;
  VO_SEPARATES(absf(u1) > s4)
  P float ra2 = a.h.x * m02 + a.h.y * m12 + a.h.z * m22;
  P float u2 = t0 * r02 + t1 * r12 + t2 * r22;
  P float s5 = ra2 + b.h.z + tol;
  VO_SEPARATES(absf(u2) > s5)
  if (!apart) {
  P float ea00 = a.h.y * m20 + a.h.z * m10;
  P float eb00 = b.h.y * m02 + b.h.z * m01;
  P float el00 = t2 * r10 - t1 * r20;
  P float s6 = ea00 + eb00 + tol;
  VO_SEPARATES(absf(el00) > s6)
  P float ea01 = a.h.y * m21 + a.h.z * m11;
  P float eb01 = b.h.z * m00 + b.h.x * m02;
  P float el01 = t2 * r11 - t1 * r21;
  P float s7 = ea01 + eb01 + tol;
  VO_SEPARATES(absf(el01) > s7)
  P float ea02 = a.h.y * m22 + a.h.z * m12;
  P float eb02 = b.h.x * m01 + b.h.y * m00;
  P float el02 = t2 * r12 - t1 * r22;
  P float s8 = ea02 + eb02 + tol;
  VO_SEPARATES(absf(el02) > s8)
  P float ea10 = a.h.z * m00 + a.h.x * m20;
  P float eb10 = b.h.y * m12 + b.h.z * m11;
  P float el10 = t0 * r20 - t2 * r00;
  P float s9 = ea10 + eb10 + tol;
  VO_SEPARATES(absf(el10) > s9)
  P float ea11 = a.h.z * m01 + a.h.x * m21;
  P float eb11 = b.h.z * m10 + b.h.x * m12;
  P float el11 = t0 * r21 - t2 * r01;
  P float s10 = ea11 + eb11 + tol;
  VO_SEPARATES(absf(el11) > s10)
  P float ea12 = a.h.z * m02 + a.h.x * m22;
  P float eb12 = b.h.x * m11 + b.h.y * m10;
  P float el12 = t0 * r22 - t2 * r02;
  P float s11 = ea12 + eb12 + tol;
  VO_SEPARATES(absf(el12) > s11)
  P float ea20 = a.h.x * m10 + a.h.y * m00;
  P float eb20 = b.h.y * m22 + b.h.z * m21;
  P float el20 = t1 * r00 - t0 * r10;
  P float s12 = ea20 + eb20 + tol;
  VO_SEPARATES(absf(el20) > s12)
  P float ea21 = a.h.x * m11 + a.h.y * m01;
  P float eb21 = b.h.z * m20 + b.h.x * m22;
  P float el21 = t1 * r01 - t0 * r11;
  P float s13 = ea21 + eb21 + tol;
  VO_SEPARATES(absf(el21) > s13)
  P float ea22 = a.h.x * m12 + a.h.y * m02;
  P float eb22 = b.h.x * m21 + b.h.y * m20;
  P float el22 = t1 * r02 - t0 * r12;
  P float s14 = ea22 + eb22 + tol;
  VO_SEPARATES(absf(el22) > s14)
  }
  }
  return !apart;
}

bool insideObstacle(vec3 v) {
  int n = int(DATA(VO_COUNTS + 2));
  int base = VO_LISTS + VO_PART_SIZE * int(DATA(VO_COUNTS));
  for (int i = 0; i < n; ++i) {
    int k = base + VO_OBST_SIZE * i;
    vec3 d = sub3(v, readV(k + 1));
    if (DATA(k) < 0.5f) {
      P float r = DATA(k + 4);
      if (dot3(d, d) <= r * r) return true;
    } else {
      vec3 l = mulTV(readM(k + 8), d);
      if (absf(l.x) <= DATA(k + 5) && absf(l.y) <= DATA(k + 6) && absf(l.z) <= DATA(k + 7)) return true;
    }
  }
  return false;
}

// The arm of the track for a tip at v on the problem's branch; false where trocar or robot IK fails.
bool solveArm(vec3 v, int sh, int el, int fl, INOUT(ArmState) st) {
  if (!solveTrocar(v, st)) return false;
  return solveRobot(sh, el, fl, st);
}

// The box of part record k on its frame (r, p), with its axis-aligned half extents.
Box partBox(int k, M3 r, vec3 p) {
  vec4 t0 = FETCH4(k);
  vec4 t1 = FETCH4(k + 4);
  vec4 t2 = FETCH4(k + 8);
  vec4 t3 = FETCH4(k + 12);
  M3 pr;
  pr.c0 = xyz(t0);
  pr.c1 = xyz(t1);
  pr.c2 = xyz(t2);
  M3 br = mulMM(r, pr);
  Box mine;
  mine.c = add3(mulMV(r, vec3(t0.w, t1.w, t2.w)), p);
  mine.a0 = br.c0;
  mine.a1 = br.c1;
  mine.a2 = br.c2;
  mine.h = xyz(t3);
  mine.r = t3.w;
  mine.e = aabbHalf(mine);
  return mine;
}

// The candidate masks of the part records (bit n of vo_cands[i]: the n-th entry of record i passed the AABB
// test). A global in GLSL, a member of the kernel's struct in C++: an array passed as an inout parameter is
// copied in and out at every call in GLSL (measured: about 14 ms of the warm map on llvmpipe).
uint vo_cands[VO_MAX_RECORDS];

// Stage 1 for the part records on frame f (r, p): the AABB tests of every listed pair; the records with a
// candidate get their bit in `recs`. The loops' control flow never depends on the sample (llvmpipe leaves a
// loop only when none of a SIMD group's fragments goes on, and runs both sides of every `if`, masked).
void frameCandidates(int f, M3 r, vec3 p, float tol, INOUT(uint) recs) {
  int parts_end = int(DATA(VO_FRAME_PARTS + f + 1));
  for (int i = int(DATA(VO_FRAME_PARTS + f)); i < parts_end; ++i) {
    int k = VO_LISTS + VO_PART_SIZE * i;
    Box mine = partBox(k, r, p);
    vec4 t4 = FETCH4(k + 16);
    int m = int(t4.y);
    int e = int(t4.x);
    uint cand = 0u;
    uint bit = 1u;
    int n = 0;
    do {  // m >= 1: the test at the end spares llvmpipe a masked pass through the body
      vec4 e0 = FETCH4(e);
      vec4 e1 = FETCH4(e + 4);
      if (!aabbsApart(mine, xyz(e0), vec3(e0.w, e1.x, e1.y), tol)) cand = cand | bit;
      bit = bit << 1;
      e = e + VO_ENTRY_SIZE;
      ++n;
    } while (n < m);
    vo_cands[i] = cand;
    if (cand != 0u) recs = recs | (1u << uint(i));
  }
}

// Frame j + 1 (link frames 1..6) from frame j (r, p): joint j's DH row.
void linkFrame(int j, ArmState st, INOUT(M3) r, INOUT(vec3) p) {
  int k = VO_DH + 9 * j;
  P float ct = st.ct[j];
  P float sn = st.st[j];
  vec3 x = comb3(ct, r.c0, sn, r.c1);
  vec3 y = sub3(scale3(ct, r.c1), scale3(sn, r.c0));
  vec3 z = r.c2;
  p = add3(p, comb3(DATA(k + 3), z, DATA(k + 2), x));
  r.c0 = x;
  r.c1 = comb3(DATA(k), y, DATA(k + 1), z);
  r.c2 = sub3(scale3(DATA(k), z), scale3(DATA(k + 1), y));
}

// Frame 7 (instrument base I, at the flange) from frame 6: the tilt and the instrument's roll.
M3 instrumentFrame(ArmState st, M3 r6) {
  M3 r = mulMM(r6, readM(VO_TILT));
  P float cr = st.cr;
  P float sr = st.sr;
  vec3 ix = comb3(cr, r.c0, sr, r.c1);
  vec3 iy = sub3(scale3(cr, r.c1), scale3(sr, r.c0));
  r.c0 = ix;
  r.c1 = iy;
  return r;
}

// Frame 8 (wrist joint L) from frame 7 (r7, p): along the shaft, turned by the pitch; p becomes its origin.
M3 wristFrame(ArmState st, M3 r7, INOUT(vec3) p) {
  P float cp = st.cp;
  P float sp = st.sp;
  p = add3(p, scale3(DATA(VO_SHAFT), r7.c2));
  M3 w;
  w.c0 = comb3(cp, r7.c2, sp, r7.c0);
  w.c1 = sub3(scale3(cp, r7.c0), scale3(sp, r7.c2));
  w.c2 = r7.c1;
  return w;
}

// Frame f of the arm in state st (collision_model.cpp armFrames: 0 base, 1..6 links, 7 instrument base I,
// 8 wrist joint L), by the same operations as armCollides (the same floats).
void armFrame(int f, ArmState st, INOUT(M3) fr, INOUT(vec3) fp) {
  M3 r = readM(VO_BASIS_FROM_CHAIN);
  vec3 p = readV(VO_BASIS_FROM_CHAIN + 9);
  fr = r;
  fp = p;
  for (int j = 0; j < 6; ++j) {
    linkFrame(j, st, r, p);
    if (f == j + 1) {
      fr = r;
      fp = p;
    }
  }
  r = instrumentFrame(st, r);
  if (f == 7) fr = r;
  if (f >= 7) fp = p;
  M3 w = wristFrame(st, r, p);
  if (f == 8) {
    fr = w;
    fp = p;
  }
}

// Stage 2: the separating-axis tests of the candidates of every record (recs: the records with candidates),
// one pair per pass, lowest record and entry first, until one overlaps. One loop for the whole arm: llvmpipe
// runs a loop's body at least once, masked, even where no fragment of the SIMD group enters it, so a loop per
// record cost a separating-axis pass per record (about 7 ms of the warm map); here a SIMD group without
// candidates pays one pass and a group with some as many as its busiest fragment has candidates. Each pass
// rebuilds its pair's frame and part box from the joints (the same operations, so the same floats as in
// stage 1).
bool candidatesOverlap(ArmState st, uint recs, float tol) {
  bool hit = false;
  while (recs != 0u && !hit) {
    int i = findLSB(recs);
    uint c = vo_cands[i];
    int n = findLSB(c);
    c = c & (c - 1u);
    vo_cands[i] = c;
    if (c == 0u) recs = recs & (recs - 1u);
    int k = VO_LISTS + VO_PART_SIZE * i;
    vec4 t4 = FETCH4(k + 16);
    M3 r;
    vec3 p;
    armFrame(int(t4.z), st, r, p);
    hit = boxesOverlap(partBox(k, r, p), readEntry(int(t4.x) + VO_ENTRY_SIZE * n), tol);
  }
  return hit;
}

// Whether the arm in state st collides with another arm or the fixed scene: the frames the boxes hang on are
// built one after the other, the part records on each get their candidates (stage 1), then the candidates
// their separating-axis tests (stage 2). Either order gives the same answer: whether any listed pair overlaps.
bool armCollides(ArmState st) {
  float tol = DATA(VO_TOL);
  uint recs = 0u;
  M3 r = readM(VO_BASIS_FROM_CHAIN);
  vec3 p = readV(VO_BASIS_FROM_CHAIN + 9);
  frameCandidates(0, r, p, tol, recs);
  for (int j = 0; j < 6; ++j) {
    linkFrame(j, st, r, p);
    frameCandidates(j + 1, r, p, tol, recs);
  }
  r = instrumentFrame(st, r);
  frameCandidates(7, r, p, tol, recs);
  M3 w = wristFrame(st, r, p);
  frameCandidates(8, w, p, tol, recs);
  return candidatesOverlap(st, recs, tol);
}

vec3 samplePoint(int a, int b) {
  P float fa = float(a) + 0.5f;
  P float fb = float(b) + 0.5f;
  return add3(readV(VO_ORIGIN), add3(scale3(fa, readV(VO_DU)), scale3(fb, readV(VO_DV))));
}

// 1 where sample (a, b) is an obstacle (unreachable, colliding, or inside a scene obstacle), else 0.
int vobsSample(int a, int b) {
  vec3 v = samplePoint(a, b);
  if (insideObstacle(v)) return 1;
  ArmState st;
  if (!solveArm(v, int(DATA(VO_BRANCH)), int(DATA(VO_BRANCH + 1)), int(DATA(VO_BRANCH + 2)), st)) return 1;
  return armCollides(st) ? 1 : 0;
}
