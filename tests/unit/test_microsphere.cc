// Unit tests of the 45-direction Heo-Xu microsphere rule (MODEL.md section 3).

#include <thrombosim/base/exceptions.h>
#include <thrombosim/materials/microsphere.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#ifndef THROMBOSIM_SHARED_DATA_DIR
#  define THROMBOSIM_SHARED_DATA_DIR ""
#endif

using namespace thrombosim::materials;

namespace
{
  /** (2n-1)!! for n >= 0, exactly (the largest needed here, 29!!, is below 2^53). */
  double
  odd_double_factorial(const unsigned int n)
  {
    double r = 1.;
    for (unsigned int k = 1; k <= 2 * n - 1 && n > 0; k += 2)
      r *= k;
    return r;
  }

  /**
   * Sphere average of x^a y^b z^c: zero if any exponent is odd, otherwise
   * (a-1)!! (b-1)!! (c-1)!! / (a+b+c+1)!!.
   */
  double
  sphere_average(const unsigned int a, const unsigned int b, const unsigned int c)
  {
    if (a % 2 || b % 2 || c % 2)
      return 0.;
    return odd_double_factorial(a / 2) * odd_double_factorial(b / 2) * odd_double_factorial(c / 2) /
           odd_double_factorial((a + b + c) / 2 + 1);
  }

  /**
   * The shared data file: $THROMBOSIM_DATA_DIR, $THROMBOSIM_SOURCE/../shared/data, the
   * configured THROMBOSIM_SHARED_DATA_DIR, or ../shared/data from the working directory up.
   */
  std::string
  data_file(const std::string &name)
  {
    std::vector<std::string> dirs;
    if (const char *env = std::getenv("THROMBOSIM_DATA_DIR"))
      dirs.emplace_back(env);
    dirs.emplace_back(THROMBOSIM_SHARED_DATA_DIR);
    for (const std::string up : {"", "../", "../../", "../../../", "../../../../"})
      dirs.push_back(up + "../shared/data");
    for (const std::string &d : dirs)
      if (!d.empty() && std::ifstream(d + "/" + name))
        return d + "/" + name;
    return "";
  }
} // namespace



// Requirement: the generated rule has 45 unit directions, one per antipodal pair, with weights
// summing to 1; 1e-15 allows the round-off of a 45-term sum of O(0.02) numbers.
TEST(Microsphere, FortyFiveUnitDirectionsWeightsSumToOne)
{
  const SphereRule &rule = microsphere_rule();
  ASSERT_EQ(rule.size(), n_microsphere_directions);
  ASSERT_EQ(rule.directions.size(), n_microsphere_directions);
  double sum = 0.;
  for (unsigned int b = 0; b < rule.size(); ++b)
    {
      sum += rule.weights[b];
      EXPECT_NEAR(rule.directions[b].norm(), 1., 2e-16);
      EXPECT_GT(rule.weights[b], 0.);
      for (unsigned int c = b + 1; c < rule.size(); ++c)
        EXPECT_LT(std::abs(rule.directions[b] * rule.directions[c]), 1. - 1e-6)
          << "directions " << b << " and " << c << " are the same axis";
    }
  EXPECT_NEAR(sum, 1., 1e-15);
}



// Requirement: sum w N(x)N = I/3 and sum w N(x)N(x)N(x)N = (dd + dd + dd)/15 (MODEL.md, "test
// both"); 1e-15 is a few ulps of the 45-term sums.
TEST(Microsphere, SecondAndFourthMoments)
{
  const SphereRule &rule = microsphere_rule();
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      {
        double m2 = 0.;
        for (unsigned int b = 0; b < rule.size(); ++b)
          m2 += rule.weights[b] * rule.directions[b][i] * rule.directions[b][j];
        EXPECT_NEAR(m2, (i == j) / 3., 1e-15) << i << j;
        for (unsigned int k = 0; k < 3; ++k)
          for (unsigned int l = 0; l < 3; ++l)
            {
              double m4 = 0.;
              for (unsigned int b = 0; b < rule.size(); ++b)
                {
                  const auto &N = rule.directions[b];
                  m4 += rule.weights[b] * N[i] * N[j] * N[k] * N[l];
                }
              const double exact =
                ((i == j) * (k == l) + (i == k) * (j == l) + (i == l) * (j == k)) / 15.;
              EXPECT_NEAR(m4, exact, 1e-15) << i << j << k << l;
            }
      }

  // The precomputed structure tensors are the same moments.
  dealii::SymmetricTensor<2, 3> M2;
  dealii::SymmetricTensor<4, 3> M4;
  for (unsigned int b = 0; b < rule.size(); ++b)
    {
      M2 += rule.weights[b] * rule.M[b];
      M4 += rule.weights[b] * rule.MM[b];
    }
  const auto I = dealii::unit_symmetric_tensor<3>();
  EXPECT_LT((M2 - I / 3.).norm(), 1e-15);
  EXPECT_LT((M4 - (dealii::outer_product(I, I) + 2. * dealii::identity_tensor<3>()) / 15.).norm(),
            1e-15);
}



// Requirement: the rule integrates every monomial x^a y^b z^c of even degree a+b+c <= 14
// exactly (degree-15 rule, even integrands); checked against the closed-form sphere averages
// to 1e-14 absolute (the averages are <= 1/3 and the sums have 45 terms).
TEST(Microsphere, EvenMonomialsExactToDegree14)
{
  const SphereRule &rule     = microsphere_rule();
  double            max_err  = 0.;
  unsigned int      n_tested = 0;
  for (unsigned int a = 0; a <= 14; ++a)
    for (unsigned int b = 0; a + b <= 14; ++b)
      for (unsigned int c = 0; a + b + c <= 14; ++c)
        {
          if ((a + b + c) % 2)
            continue;
          double q = 0.;
          for (unsigned int p = 0; p < rule.size(); ++p)
            {
              const auto &N = rule.directions[p];
              q += rule.weights[p] * std::pow(N[0], a) * std::pow(N[1], b) * std::pow(N[2], c);
            }
          const double exact = sphere_average(a, b, c);
          EXPECT_NEAR(q, exact, 1e-14) << "x^" << a << " y^" << b << " z^" << c;
          max_err = std::max(max_err, std::abs(q - exact));
          ++n_tested;
        }
  EXPECT_EQ(n_tested, 372u);
  std::cout << "[ info ] " << n_tested << " even monomials, max error " << max_err << std::endl;

  // Degree 16 is not integrated exactly: the rule is not better than claimed.
  double q = 0.;
  for (unsigned int p = 0; p < rule.size(); ++p)
    q += rule.weights[p] * std::pow(rule.directions[p][0], 16);
  EXPECT_GT(std::abs(q - sphere_average(16, 0, 0)), 1e-8);
}



// Requirement: the rule generated from the orbit table equals the reference data file
// ../shared/data/microsphere45.csv, each direction matched up to sign; 2e-16 is one ulp of
// the printed 16-17 digit values.
TEST(Microsphere, GeneratedRuleEqualsDataFile)
{
  const std::string file = data_file("microsphere45.csv");
  ASSERT_FALSE(file.empty()) << "microsphere45.csv not found; set THROMBOSIM_DATA_DIR";
  const SphereRule  ref = read_sphere_rule_csv(file);
  const SphereRule &gen = microsphere_rule();
  ASSERT_EQ(ref.size(), gen.size());

  std::vector<bool> used(ref.size(), false);
  double            max_dir = 0., max_w = 0.;
  for (unsigned int b = 0; b < gen.size(); ++b)
    {
      int best = -1;
      for (unsigned int c = 0; c < ref.size(); ++c)
        if (std::abs(std::abs(gen.directions[b] * ref.directions[c]) - 1.) < 1e-12)
          best = c;
      ASSERT_GE(best, 0) << "direction " << b << " not in the data file";
      ASSERT_FALSE(used[best]);
      used[best]        = true;
      const double sign = (gen.directions[b] * ref.directions[best] > 0.) ? 1. : -1.;
      max_dir = std::max(max_dir, (gen.directions[b] - sign * ref.directions[best]).norm());
      max_w   = std::max(max_w, std::abs(gen.weights[b] - ref.weights[best]) / ref.weights[best]);
    }
  EXPECT_LT(max_dir, 2.3e-16);
  EXPECT_LT(max_w, 2.3e-16);
  std::cout << "[ info ] max direction difference " << max_dir << ", max relative weight "
            << "difference " << max_w << std::endl;
}



// Requirement: the canonical representative of each antipodal pair is deterministic (last
// non-zero coordinate positive, the data file's convention); exact.
TEST(Microsphere, CanonicalRepresentatives)
{
  const SphereRule &rule = microsphere_rule();
  for (const auto &N : rule.directions)
    {
      int last = 2;
      while (last >= 0 && N[last] == 0.)
        --last;
      ASSERT_GE(last, 0);
      EXPECT_GT(N[last], 0.);
    }
  const SphereRule again = make_heo_xu_45_rule();
  for (unsigned int b = 0; b < rule.size(); ++b)
    EXPECT_EQ((rule.directions[b] - again.directions[b]).norm(), 0.);
}



// Requirement: a malformed rule file is rejected with an InputError naming file and line
// (STYLE.md habit 6); no tolerance.
TEST(Microsphere, MalformedFileIsAnInputError)
{
  const std::string name = "/tmp/thrombosim_bad_rule_" + std::to_string(::getpid()) + ".csv";
  {
    std::ofstream out(name);
    out << "x,y,z,w\n1,0,0,0.5\n0,1,zero,0.5\n";
  }
  try
    {
      read_sphere_rule_csv(name);
      FAIL() << "no exception";
    }
  catch (const thrombosim::InputError &e)
    {
      const std::string what = e.what();
      EXPECT_NE(what.find(name), std::string::npos);
      EXPECT_NE(what.find("line 3"), std::string::npos);
    }
  std::remove(name.c_str());
  EXPECT_THROW(read_sphere_rule_csv("/nonexistent/rule.csv"), thrombosim::InputError);
}
