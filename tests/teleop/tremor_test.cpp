// Tremor cancellation (docs/teleop.md "Tremor cancellation"): a tremor component in the 8-12 Hz band
// is attenuated by at least 20 dB while 1 Hz intended motion passes with less than
// 1 dB loss and less than 30 ms delay, at 100 Hz to 1 kHz sampling; a plain 4 Hz
// Butterworth low-pass, measured the same way, cannot do both.
#include "aramis/teleop/tremor_canceller.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "signal_fit.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::teleop;
using aramis::test::decibels;
using aramis::test::fitSinusoids;

namespace {

constexpr double kPi = std::numbers::pi;

struct Response {
  double tremor_db = 0.0;  // output/input amplitude of the tremor component
  double motion_db = 0.0;  // output/input amplitude of the 1 Hz motion
  double motion_delay_s = 0.0;
};

struct Signal {
  double motion_mm = 20.0, motion_hz = 1.0;
  double tremor_mm = 0.3, tremor_hz = 10.0, tremor_phase = 0.7;
  double at(double t) const {
    return motion_mm * std::sin(2 * kPi * motion_hz * t) + tremor_mm * std::sin(2 * kPi * tremor_hz * t + tremor_phase);
  }
};

// Runs `filter` over 8 s of the signal and measures the last 4 s (after convergence).
template <class Filter>
Response measure(Filter&& filter, const Signal& s, double rate_hz) {
  std::vector<double> t, y;
  const int n = static_cast<int>(8.0 * rate_hz);
  for (int i = 0; i < n; ++i) {
    const double ti = i / rate_hz;
    const double out = filter(s.at(ti));
    if (ti >= 4.0) {
      t.push_back(ti);
      y.push_back(out);
    }
  }
  const auto c = fitSinusoids(t, y, {s.motion_hz, s.tremor_hz});
  Response r;
  r.motion_db = decibels(c[0].amplitude / s.motion_mm);
  r.tremor_db = decibels(c[1].amplitude / s.tremor_mm);
  double lag = -c[0].phase_rad;  // input motion phase is 0
  while (lag < -kPi) lag += 2 * kPi;
  while (lag > kPi) lag -= 2 * kPi;
  r.motion_delay_s = lag / (2 * kPi * s.motion_hz);
  return r;
}

Response measureCanceller(const Signal& s, double rate_hz, const TremorFilterParams& p = {}) {
  TremorCanceller c(p, rate_hz);
  return measure([&](double x) { return c.step(x); }, s, rate_hz);
}

}  // namespace

TEST(TremorCanceller, TenHertzTremorRemovedOneHertzMotionKept) {
  for (double rate : {100.0, 250.0, 500.0, 1000.0}) {
    const Response r = measureCanceller(Signal{}, rate);
    EXPECT_LT(r.tremor_db, -20.0) << rate << " Hz";
    EXPECT_GT(r.motion_db, -1.0) << rate << " Hz";
    EXPECT_LT(std::abs(r.motion_delay_s), 0.030) << rate << " Hz";
  }
}

TEST(TremorCanceller, TracksTremorAcrossThePhysiologicalBand) {
  aramis::test::Random rnd(60);
  for (int i = 0; i < 12; ++i) {
    Signal s;
    s.tremor_hz = rnd.uniform(8.0, 12.0);
    s.tremor_mm = rnd.uniform(0.1, 0.5);
    s.tremor_phase = rnd.uniform(-kPi, kPi);
    s.motion_mm = rnd.uniform(5.0, 30.0);
    s.motion_hz = rnd.uniform(0.3, 1.5);
    const double rate = i % 2 ? 1000.0 : 200.0;
    const Response r = measureCanceller(s, rate);
    EXPECT_LT(r.tremor_db, -20.0) << s.tremor_hz << " Hz tremor at " << rate;
    EXPECT_GT(r.motion_db, -1.0) << s.motion_hz << " Hz motion";
    EXPECT_LT(std::abs(r.motion_delay_s), 0.030);
  }
}

TEST(TremorCanceller, FrequencyEstimateConvergesToTheTremor) {
  for (double f : {8.0, 9.5, 11.0, 12.0}) {
    TremorCanceller c({}, 1000.0);
    Signal s;
    s.tremor_hz = f;
    for (int i = 0; i < 6000; ++i) c.step(s.at(i / 1000.0));
    EXPECT_NEAR(c.frequencyHz(), f, 0.3) << f;
    EXPECT_NEAR(c.amplitude(), s.tremor_mm, 0.1 * s.tremor_mm) << f;
  }
}

TEST(TremorCanceller, WithoutTremorTheMotionIsUnchanged) {
  Signal s;
  s.tremor_mm = 0.0;
  TremorCanceller c({}, 1000.0);
  double worst = 0.0;
  for (int i = 0; i < 8000; ++i) {
    const double x = s.at(i / 1000.0);
    const double y = c.step(x);
    if (i > 2000) worst = std::max(worst, std::abs(y - x));
  }
  EXPECT_LT(worst, 0.2);  // mm, against 20 mm of motion
}

TEST(TremorCanceller, RestingInputStaysPut) {
  TremorCanceller c({}, 1000.0);
  c.settle(123.0);
  for (int i = 0; i < 3000; ++i) ASSERT_NEAR(c.step(123.0), 123.0, 1e-9);
}

TEST(TremorCanceller, PlainLowPassCannotDoBoth) {
  // The reference point of the issue: a 2nd-order 4 Hz Butterworth attenuates 10 Hz by only
  // about 16 dB and delays 1 Hz motion by tens of milliseconds.
  Biquad lp(butterworthLowPass(4.0, 1000.0));
  const Response r = measure([&](double x) { return lp.step(x); }, Signal{}, 1000.0);
  EXPECT_GT(r.tremor_db, -20.0);
  EXPECT_GT(r.motion_delay_s, 0.030);
  // The measured figures agree with the filter's own frequency response (independent check).
  const auto h10 = butterworthLowPass(4.0, 1000.0).response(2 * kPi * 10.0 / 1000.0);
  EXPECT_NEAR(r.tremor_db, decibels(std::abs(h10)), 0.2);
}

TEST(TremorCanceller, InvalidParametersAreRefused) {
  TremorFilterParams p;
  p.harmonics = 0;
  EXPECT_THROW(TremorCanceller(p, 1000.0), std::invalid_argument);
  EXPECT_THROW(TremorCanceller({}, 20.0), std::invalid_argument);  // 16 Hz band above Nyquist
  p = {};
  p.highpass_hz = 7.0;
  EXPECT_THROW(TremorCanceller(p, 1000.0), std::invalid_argument);
}

TEST(TremorCanceller, DriftingModulatedTremorWithHarmonicIsReducedBy18dB) {
  // A more physiological tremor: frequency wandering 8.5-11.5 Hz, amplitude modulated by a third,
  // a 5 % second harmonic; voluntary motion of two slow components. Residual = output - motion.
  for (double rate : {100.0, 1000.0}) {
    TremorCanceller c({}, rate);
    double phase = 0.0, residual2 = 0.0, tremor2 = 0.0;
    for (int i = 0; i < static_cast<int>(10 * rate); ++i) {
      const double t = i / rate;
      phase += 2 * kPi * (10.0 + 1.5 * std::sin(2 * kPi * 0.1 * t)) / rate;
      const double amp = 0.3 + 0.1 * std::sin(2 * kPi * 0.3 * t);
      const double motion = 20.0 * std::sin(2 * kPi * 0.8 * t) + 5.0 * std::sin(2 * kPi * 0.23 * t);
      const double tremor = amp * (std::sin(phase) + 0.05 * std::sin(2 * phase));
      const double out = c.step(motion + tremor);
      if (t < 2.0) continue;
      residual2 += (out - motion) * (out - motion);
      tremor2 += tremor * tremor;
    }
    EXPECT_LT(10.0 * std::log10(residual2 / tremor2), -18.0) << rate << " Hz";
  }
}
