// Unit tests of the base layer: load curves, time stepping, list parsing.
#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/load_curve.h>
#include <thrombosim/base/text.h>
#include <thrombosim/base/time_stepper.h>

#include <gtest/gtest.h>

using namespace thrombosim;

// Requirement: load curves interpolate linearly and hold their end values (exact arithmetic).
TEST(LoadCurve, InterpolatesAndHolds)
{
  LoadCurveRegistry r;
  r.parse("ramp: 0 0, 100 1; pulse: 0 0, 1 2, 2 0");
  EXPECT_DOUBLE_EQ(r.get("ramp").value(50.), 0.5);
  EXPECT_DOUBLE_EQ(r.get("ramp").value(1e4), 1.);
  EXPECT_DOUBLE_EQ(r.get("ramp").value(-1.), 0.);
  EXPECT_DOUBLE_EQ(r.get("pulse").value(1.5), 1.);
  EXPECT_DOUBLE_EQ(r.get("").value(3.), 1.);
  EXPECT_THROW(r.get("missing"), InputError);
  // A repeated time is a jump, left-continuous: off up to and at t = 7, on after it.
  LoadCurveRegistry j;
  j.parse("on: 0 0, 7 0, 7 1");
  EXPECT_DOUBLE_EQ(j.get("on").value(6.999), 0.);
  EXPECT_DOUBLE_EQ(j.get("on").value(7.), 0.);
  EXPECT_DOUBLE_EQ(j.get("on").value(7.001), 1.);
  EXPECT_DOUBLE_EQ(j.get("on").value(100.), 1.);
  LoadCurveRegistry bad;
  EXPECT_THROW(bad.parse("x: 0 0, 0 1, 0 2"), InputError);
  EXPECT_THROW(bad.parse("w: 1 0, 0 1"), InputError);
  EXPECT_THROW(bad.parse("y 0 0"), InputError);
  EXPECT_THROW(bad.parse("z: 0 a"), InputError);
}

// Requirement: the stepper hits every must-point exactly, grows on easy steps, cuts on failure.
TEST(TimeStepper, MustPointsGrowthCutback)
{
  TimeStepper::Settings s;
  s.end_time     = 10.;
  s.initial_step = 0.3;
  s.min_step     = 0.01;
  s.max_step     = 2.;
  s.growth       = 2.;
  s.must_points  = {1., 7.};
  TimeStepper         ts(s);
  std::vector<double> times;
  bool                failed_once = false;
  while (!ts.finished())
    {
      if (!failed_once && ts.time() > 2.)
        {
          const double before = ts.next_step();
          ASSERT_TRUE(ts.reject());
          EXPECT_LT(ts.next_step(), before);
          failed_once = true;
        }
      ts.accept(1);
      times.push_back(ts.time());
    }
  EXPECT_NE(std::find(times.begin(), times.end(), 1.), times.end());
  EXPECT_NE(std::find(times.begin(), times.end(), 7.), times.end());
  EXPECT_EQ(times.back(), 10.);
  for (std::size_t i = 1; i < times.size(); ++i)
    EXPECT_LE(times[i] - times[i - 1], 2. + 1e-12);
  // A step that cannot be cut below the minimum reports failure.
  TimeStepper::Settings tight = s;
  tight.initial_step = tight.min_step = 0.01;
  TimeStepper t2(tight);
  EXPECT_FALSE(t2.reject());
}

// Requirement: an error message is printed as one line safe on a terminal: control bytes,
// DEL and bytes outside valid UTF-8 quoted as \xNN, valid UTF-8 kept, white space folded, a
// long word cut with the count of what was cut, the line bounded.
TEST(Text, PrintableLine)
{
  using thrombosim::printable_line;
  EXPECT_EQ(printable_line("a\x1b[2Jb\x07 c\x7f"), "a\\x1b[2Jb\\x07 c\\x7f");
  EXPECT_EQ(printable_line("  one\n\ttwo  "), "one two");
  EXPECT_EQ(printable_line("caf\xc3\xa9 \xe2\x82\xac"), "caf\xc3\xa9 \xe2\x82\xac"); // é, €
  EXPECT_EQ(printable_line("x\xff\xc3"), "x\\xff\\xc3"); // invalid, truncated UTF-8
  EXPECT_EQ(printable_line(std::string(130, 'y')),
            std::string(120, 'y') + "...[10 more characters]");
  const std::string many = printable_line(std::string(3000, 'z'), 5000, 2000);
  EXPECT_EQ(many, std::string(2000, 'z') + "...[cut]");
}

// Requirement: only well-formed UTF-8 (RFC 3629) passes unquoted: overlong forms, surrogates,
// code points above U+10FFFF and the lead bytes F5-FF are quoted byte by byte.
TEST(Text, PrintableLineRejectsMalformedUtf8)
{
  using thrombosim::printable_line;
  EXPECT_EQ(printable_line("\xe0\x80\xaf"), "\\xe0\\x80\\xaf");          // overlong '/'
  EXPECT_EQ(printable_line("\xed\xa0\x80"), "\\xed\\xa0\\x80");          // a surrogate
  EXPECT_EQ(printable_line("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80"); // above U+10FFFF
  EXPECT_EQ(printable_line("\xf8\x88\x80"), "\\xf8\\x88\\x80");          // no such lead byte
  EXPECT_EQ(printable_line("\xf0\x9f\x98\x80"), "\xf0\x9f\x98\x80");     // U+1F600 stays
}
