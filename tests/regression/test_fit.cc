// thrombosim fit (problems/fit.h, issue 13): the closed-form uniaxial response, the round trip
// from Table 1, the covariance against a brute-force Hessian, and the messages on bad input.

#include <thrombosim/base/exceptions.h>
#include <thrombosim/io/fit_parameters.h>
#include <thrombosim/problems/fit.h>

#include "../test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace fs = std::filesystem;
using namespace thrombosim;
using namespace thrombosim::fit;
using thrombosim::testing::read_text;
using thrombosim::testing::source_dir;

namespace
{
  fs::path
  scratch(const std::string &name)
  {
    return thrombosim::testing::scratch_directory("fit-" + name);
  }

  /** Table 1: mu, lambda, k1_f, k2_f, k1_c, k2_c. */
  const Values table1{{0.0038, 0.058, 0.01, 0., 1.031, 6.559}};

  /**
   * The homogeneous uniaxial response, written here independently of the program's material
   * code: F = diag(a, a, l), W = phi_g W^g + phi_f sum_b w_b k1/4 (IV_b - 1)^2 [IV_b > 1]
   * (fibrin, k2 = 0, IV_g = 1, lambda_p = 1), IV_b = a^2 (1 - n_b^2) + l^2 n_b^2 with n_b the
   * axial component of direction b (the 45-direction rule of data/microsphere45.csv is
   * symmetric under permutations of the axes). The lateral stress vanishes where dW/da = 0
   * (bisection); the grip force is dW/dl times the reference area.
   */
  class ClosedForm
  {
  public:
    ClosedForm(const double phi_g, const double phi_f, const Values &p)
      : phi_g(phi_g)
      , phi_f(phi_f)
      , p(p)
    {
      std::istringstream in(read_text(source_dir() + "/data/microsphere45.csv"));
      std::string        line;
      std::getline(in, line); // header
      while (std::getline(in, line))
        if (!line.empty())
          {
            std::array<double, 4> r;
            std::stringstream     s(line);
            for (double &v : r)
              {
                std::string c;
                std::getline(s, c, ',');
                v = std::stod(c);
              }
            n2.push_back(r[2] * r[2]);
            w.push_back(r[3]);
          }
    }

    /** dW/da (2 P_rr) and dW/dl (P_zz). */
    std::array<double, 2>
    derivatives(const double a, const double l) const
    {
      const double lnJ = std::log(a * a * l);
      const double mu = p[0], la = p[1], k1 = p[2];
      double       da = phi_g * (2. * mu * a - 2. * mu / a + 2. * la * lnJ / a);
      double       dl = phi_g * (mu * l - mu / l + la * lnJ / l);
      for (std::size_t b = 0; b < w.size(); ++b)
        {
          const double IV = a * a * (1. - n2[b]) + l * l * n2[b];
          if (IV > 1.)
            {
              da += phi_f * w[b] * k1 * (IV - 1.) * a * (1. - n2[b]);
              dl += phi_f * w[b] * k1 * (IV - 1.) * l * n2[b];
            }
        }
      return {{da, dl}};
    }

    double
    force(const double l, const double radius) const
    {
      double lo = 0.3, hi = 1.;
      for (int it = 0; it < 200 && hi - lo > 1e-16; ++it)
        {
          const double mid                        = 0.5 * (lo + hi);
          (derivatives(mid, l)[0] > 0. ? hi : lo) = mid;
        }
      return derivatives(0.5 * (lo + hi), l)[1] * M_PI * radius * radius;
    }

  private:
    const double        phi_g, phi_f;
    const Values        p;
    std::vector<double> n2, w;
  };

  std::string
  parameter_block(const std::string &name,
                  const bool         estimate,
                  const double       value,
                  const double       start)
  {
    std::ostringstream s;
    s << std::setprecision(17) << "  subsection " << name
      << "\n    set Estimate = " << (estimate ? "true" : "false") << "\n    set Value = " << value
      << "\n    set Start = " << start << "\n  end\n";
    return s.str();
  }

  /** The stretches of the synthetic curves: 1.02 to 1.20. */
  const char *stretches = "1.02, 1.04, 1.06, 1.08, 1.10, 1.12, 1.14, 1.16, 1.18, 1.20";

  /**
   * The two samples of the paper (2 and 4 weeks), starts 30-40 % off Table 1 (mu x 0.6, lambda
   * x 1.4, k1_f x 0.7, k1_c x 1.35, k2_c x 0.6); with @p ground false mu and lambda are held.
   * (From the opposite offsets, x 1.4, 0.65, 1.3, 0.6, 1.45, Levenberg-Marquardt ends in a
   * local minimum with a residual rms of 3.5e-4: doc/fitting.md.)
   */
  std::string
  two_samples(const fs::path &d, const bool ground)
  {
    std::ostringstream s;
    s << "subsection Fit\n  set Samples = week2, week4\n"
      << "  subsection week2\n    set Length = 4\n    set Diameter = 1.2\n"
      << "    set Fractions = 1, 7, 2\n    set Data = " << (d / "week2.csv").string()
      << "\n    set Synthetic stretches = " << stretches << "\n  end\n"
      << "  subsection week4\n    set Length = 3\n    set Diameter = 0.7\n"
      << "    set Fractions = 1, 0, 9\n    set Data = " << (d / "week4.csv").string()
      << "\n    set Synthetic stretches = " << stretches << "\n  end\n"
      << parameter_block("mu", ground, table1[0], 0.6 * table1[0])
      << parameter_block("lambda", ground, table1[1], 1.4 * table1[1])
      << parameter_block("k1_f", true, table1[2], 0.7 * table1[2])
      << parameter_block("k2_f", false, table1[3], table1[3])
      << parameter_block("k1_c", true, table1[4], 1.35 * table1[4])
      << parameter_block("k2_c", true, table1[5], 0.6 * table1[5]) << "end\n";
    return s.str();
  }

  /** Synthetic data of @p text's samples (noise relative to each sample's largest force). */
  Settings
  synthetic(const std::string &text, const double noise, const unsigned int seed)
  {
    const Settings s = read_settings(text, true, {}, true);
    write_curves(s, synthesise(s, noise, seed));
    return read_settings(text, true, {});
  }

  void
  print(const Result &r)
  {
    std::cout << "  " << r.iterations.size() << " iterations, " << r.fe_runs << " FE runs, "
              << r.wall_seconds << " s; " << r.termination << "\n";
    for (std::size_t j = 0; j < r.estimated.size(); ++j)
      std::cout << "  " << parameter_names()[r.estimated[j]] << " = " << r.values[r.estimated[j]]
                << " +- " << r.sigma[j] << " (true " << table1[r.estimated[j]] << ")\n";
  }
} // namespace


// Requirement: the FE sample with fibrin and ground substance only (drained, frictionless
// grips) reproduces the closed-form homogeneous uniaxial response to 1e-6 at the Table 1
// values, and a one-sample fit of mu, lambda, k1_f to that closed form from a start 30-40 %
// off returns a curve equal to it to 1e-6 and the true parameters.
TEST(Fit, FibrinOnlyEqualsClosedForm)
{
  const fs::path            d = scratch("closed");
  const std::vector<double> l{1.03, 1.06, 1.09, 1.12, 1.15, 1.18, 1.21, 1.24, 1.27, 1.30};
  const ClosedForm          exact(1. / 8., 7. / 8., table1);
  {
    std::ofstream out(d / "fibrin.csv");
    out << std::setprecision(17) << "stretch,force\n";
    for (const double s : l)
      out << s << "," << exact.force(s, 0.6) << "\n";
  }
  std::ostringstream text;
  text << "subsection Fit\n  set Samples = fibrin\n  subsection fibrin\n    set Length = 4\n"
       << "    set Diameter = 1.2\n    set Fractions = 1, 7, 0\n    set Data = "
       << (d / "fibrin.csv").string() << "\n  end\n"
       << parameter_block("mu", true, table1[0], 1.4 * table1[0])
       << parameter_block("lambda", true, table1[1], 0.7 * table1[1])
       << parameter_block("k1_f", true, table1[2], 1.3 * table1[2])
       << parameter_block("k1_c", false, table1[4], table1[4])
       << parameter_block("k2_c", false, table1[5], table1[5]) << "end\n";
  const Settings s = read_settings(text.str(), true, {});

  // The FE model at the truth against the closed form. 1e-6: Newton stops at 1e-11 of the
  // residual and the drained step leaves p ~ 1e-13 MPa; the FE space holds the homogeneous
  // (linear) displacement exactly, so only these remain.
  const std::vector<double> fe    = simulate(s, s.samples[0], table1, l);
  double                    scale = 0., err = 0.;
  for (std::size_t i = 0; i < l.size(); ++i)
    {
      scale = std::max(scale, std::abs(exact.force(l[i], 0.6)));
      err   = std::max(err, std::abs(fe[i] - exact.force(l[i], 0.6)));
    }
  std::cout << "  FE vs closed form at Table 1: " << err / scale << " (max force " << scale
            << " N)\n";
  EXPECT_LT(err / scale, 1e-6);

  const Result r = estimate(s, true);
  print(r);
  ASSERT_TRUE(r.converged) << r.termination;
  double curve = 0.;
  for (std::size_t i = 0; i < l.size(); ++i)
    curve = std::max(curve, std::abs(r.fitted_curves[0][i] - exact.force(l[i], 0.6)));
  EXPECT_LT(curve / scale, 1e-6);
  for (const unsigned int i : r.estimated)
    EXPECT_LT(std::abs(r.values[i] / table1[i] - 1.), 1e-6) << parameter_names()[i];
}


// Requirement: curves synthesised by the program from Table 1 for the two samples of the
// paper are fitted from a start 30-40 % off: without noise all five estimates (mu, lambda,
// k1_f, k1_c, k2_c) are within 1 % of the truth; with 1 % Gaussian noise (seed 1) the
// parameters these data determine (k1_f, k1_c, k2_c; mu and lambda held: with 1 % noise their
// standard errors exceed their values, see the first part) each lie within 2 reported
// standard errors of the truth; and that covariance agrees with s^2 H^-1, H a brute-force
// central-difference Hessian of the objective at the estimate, to 5 % (entries relative to
// sqrt(C_ii C_jj)).
TEST(Fit, RoundTripTable1)
{
  const fs::path d = scratch("roundtrip");
  {
    const Settings s = synthetic(two_samples(d, true), 0., 1);
    const Result   r = estimate(s, true);
    std::cout << "without noise:\n";
    print(r);
    EXPECT_TRUE(r.converged) << r.termination;
    ASSERT_TRUE(r.covariance_ok) << r.covariance_message;
    for (std::size_t j = 0; j < r.estimated.size(); ++j)
      {
        const unsigned int i = r.estimated[j];
        EXPECT_LT(std::abs(r.values[i] / table1[i] - 1.), 0.01) << parameter_names()[i];
        std::cout << "  standard error of " << parameter_names()[i]
                  << " at a 1 % residual rms: " << 0.01 * std::sqrt(r.unit_covariance[j][j])
                  << "\n";
      }
    // The identifiability that motivates holding mu and lambda below: at 1 % noise their
    // standard errors would exceed the values themselves, those of k1_c and k2_c would not.
    EXPECT_GT(0.01 * std::sqrt(r.unit_covariance[0][0]), table1[mu]);
    EXPECT_GT(0.01 * std::sqrt(r.unit_covariance[1][1]), table1[lambda]);
    EXPECT_LT(0.01 * std::sqrt(r.unit_covariance[3][3]), 0.5 * table1[k1_c]);
    EXPECT_LT(0.01 * std::sqrt(r.unit_covariance[4][4]), 0.5 * table1[k2_c]);
  }
  const Settings s = synthetic(two_samples(d, false), 0.01, 1);
  const Result   r = estimate(s, true);
  std::cout << "with 1 % noise:\n";
  print(r);
  EXPECT_TRUE(r.converged) << r.termination;
  ASSERT_TRUE(r.covariance_ok) << r.covariance_message;
  EXPECT_TRUE(r.at_bound.empty());
  const std::size_t n = r.estimated.size();
  for (std::size_t j = 0; j < n; ++j)
    {
      const unsigned int i = r.estimated[j];
      EXPECT_LT(std::abs(r.values[i] - table1[i]), 2. * r.sigma[j]) << parameter_names()[i];
    }
  std::cout << "  correlation:\n";
  for (std::size_t a = 0; a < n; ++a)
    {
      std::cout << "   ";
      for (std::size_t b = 0; b < n; ++b)
        std::cout << " " << std::setw(7) << std::fixed << std::setprecision(3)
                  << r.correlation[a][b];
      std::cout << std::defaultfloat << "\n";
    }

  // The Hessian of f = 1/2 sum r^2 by central differences of FE objectives, steps 1e-3 of
  // each estimate (truncation ~1e-6 relative; the FE objective is exact to ~1e-11).
  std::vector<double> h(n);
  for (std::size_t j = 0; j < n; ++j)
    h[j] = 1e-3 * r.values[r.estimated[j]];
  const auto f = [&](const std::vector<std::pair<std::size_t, double>> &steps) {
    Values v = r.values;
    for (const auto &[j, k] : steps)
      v[r.estimated[j]] += k * h[j];
    return objective(s, v);
  };
  const double                     f0 = f({});
  std::vector<std::vector<double>> H(n, std::vector<double>(n));
  for (std::size_t a = 0; a < n; ++a)
    {
      H[a][a] = (f({{a, 1.}}) - 2. * f0 + f({{a, -1.}})) / (h[a] * h[a]);
      for (std::size_t b = 0; b < a; ++b)
        H[a][b] = H[b][a] = (f({{a, 1.}, {b, 1.}}) - f({{a, 1.}, {b, -1.}}) -
                             f({{a, -1.}, {b, 1.}}) + f({{a, -1.}, {b, -1.}})) /
                            (4. * h[a] * h[b]);
    }
  // s^2 H^-1 by Gauss-Jordan elimination with partial pivoting.
  std::vector<std::vector<double>> A = H, C(n, std::vector<double>(n, 0.));
  for (std::size_t i = 0; i < n; ++i)
    C[i][i] = 1.;
  for (std::size_t c = 0; c < n; ++c)
    {
      std::size_t piv = c;
      for (std::size_t i = c + 1; i < n; ++i)
        if (std::abs(A[i][c]) > std::abs(A[piv][c]))
          piv = i;
      std::swap(A[c], A[piv]);
      std::swap(C[c], C[piv]);
      const double diag = A[c][c];
      for (std::size_t k = 0; k < n; ++k)
        A[c][k] /= diag, C[c][k] /= diag;
      for (std::size_t i = 0; i < n; ++i)
        if (i != c)
          {
            const double m = A[i][c];
            for (std::size_t k = 0; k < n; ++k)
              A[i][k] -= m * A[c][k], C[i][k] -= m * C[c][k];
          }
    }
  double worst = 0.;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      {
        const double cH = r.residual_variance * C[a][b];
        worst           = std::max(worst,
                         std::abs(r.covariance[a][b] - cH) /
                           std::sqrt(r.covariance[a][a] * r.covariance[b][b]));
      }
  std::cout << "  covariance vs s^2 H^-1 (brute-force Hessian): " << worst << "\n";
  EXPECT_LT(worst, 0.05);
}


namespace
{
  /** A one-sample fibrin case reading @p data, with @p extra lines inside subsection Fit. */
  std::string
  fibrin_case(const fs::path &data, const std::string &extra = "")
  {
    std::ostringstream s;
    s << "subsection Fit\n  set Samples = fibrin\n"
      << extra
      << "  subsection fibrin\n    set Fractions = 1, 7, 0\n    set Data = " << data.string()
      << "\n  end\n  subsection k1_c\n    set Estimate = false\n  end\n"
      << "  subsection k2_c\n    set Estimate = false\n  end\nend\n";
    return s.str();
  }

  /** The InputError message of reading @p text ("" if it reads). */
  std::string
  input_error(const std::string &text)
  {
    try
      {
        read_settings(text, true, {});
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }

  void
  expect_contains(const std::string &message, const std::vector<std::string> &parts)
  {
    EXPECT_FALSE(message.empty());
    for (const std::string &p : parts)
      EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
  }

  using Cli = thrombosim::testing::CliResult;

  Cli
  cli(const std::string &args, const fs::path &dir)
  {
    return thrombosim::testing::run_cli(args, dir);
  }
} // namespace


// Requirement: bad data get one clear message naming the file and line (a stretch that does
// not increase, a NaN, too few points, a missing column) or the parameter (a start on its
// bound, a constituent no sample contains).
TEST(Fit, BadDataMessages)
{
  const fs::path d    = scratch("bad");
  const auto     data = [&](const std::string &name, const std::string &rows) {
    std::ofstream(d / name) << "# a comment\nstretch,force\n" << rows;
    return d / name;
  };
  expect_contains(input_error(fibrin_case(data("a.csv", "1.05,0.1\n1.10,0.2\n1.08,0.3\n"))),
                  {"a.csv", "line 5", "increase strictly"});
  expect_contains(input_error(fibrin_case(data("b.csv", "1.05,0.1\n1.10,nan\n1.15,0.3\n"))),
                  {"b.csv", "line 4", "not a finite number"});
  expect_contains(input_error(fibrin_case(data("c.csv", "1.05,0.1\n1.10,0.2\n"))),
                  {"c.csv", "2 data points", "at least 3"});
  {
    std::ofstream(d / "d.csv") << "stretch,load\n1.05,0.1\n1.1,0.2\n1.2,0.3\n";
    expect_contains(input_error(fibrin_case(d / "d.csv")), {"d.csv", "line 1", "force"});
  }
  const fs::path good = data("good.csv", "1.05,0.1\n1.10,0.2\n1.15,0.3\n1.2,0.4\n");
  EXPECT_EQ(input_error(fibrin_case(good)), "");
  expect_contains(input_error(fibrin_case(good, "  subsection mu\n    set Start = 1e-6\n  end\n")),
                  {"Fit/mu", "bounds"});
  expect_contains(input_error(fibrin_case(good) + "subsection Fit\n  subsection k1_c\n"
                                                  "    set Estimate = true\n  end\nend\n"),
                  {"Fit/k1_c", "collagen"});
  expect_contains(input_error(fibrin_case(d / "none.csv")), {"none.csv", "cannot open"});
}


// Requirement: the command line fits, writes its results (the fitted .prm fragment is a valid
// part of a case: thrombosim check reads it), the figure is a real image; an estimate that
// ends on its bound, and an FE model that cannot run at the start, end with one clear message
// and a non-zero status, never a crash.
TEST(Fit, CommandLine)
{
  const fs::path            d = scratch("cli");
  const std::vector<double> l{1.05, 1.10, 1.15, 1.20, 1.25, 1.30};
  const ClosedForm          exact(1. / 8., 7. / 8., table1);
  {
    std::ofstream out(d / "fibrin.csv");
    out << std::setprecision(17) << "stretch,force\n";
    for (const double s : l)
      out << s << "," << exact.force(s, 0.6) << "\n";
  }
  std::ofstream(d / "fit.prm") << fibrin_case(d / "fibrin.csv",
                                              "  set Output directory = " + (d / "out").string() +
                                                "\n");
  const Cli ok = cli("fit " + (d / "fit.prm").string(), d);
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(ok.out.find("k1_f = 0.01"), std::string::npos) << ok.out;
  // fit_parameters.csv through its header: the estimate of k1_f.
  {
    std::istringstream in(read_text((d / "out" / "fit_parameters.csv").string()));
    std::string        header, line;
    std::getline(in, header);
    EXPECT_EQ(header.substr(0, 43), "parameter,estimate,standard_error,relative_");
    bool found = false;
    while (std::getline(in, line))
      if (line.rfind("k1_f,", 0) == 0)
        {
          found = true;
          EXPECT_NEAR(std::stod(line.substr(5)), table1[k1_f], 1e-8);
        }
    EXPECT_TRUE(found);
  }
  // The fragment appended to a case: thrombosim check reads it.
  std::ofstream(d / "case.prm") << "subsection Mesh\n  set Box subdivisions = 1, 1, 1\nend\n"
                                << read_text((d / "out" / "fitted.prm").string());
  EXPECT_EQ(cli("check " + (d / "case.prm").string(), d).status, 0);
  // The figure: a PNG of some size that is not blank (its bytes vary).
  const std::string fig = source_dir() + "/scripts/fit-figure " + (d / "out").string();
  ASSERT_EQ(std::system((fig + " > /dev/null").c_str()), 0);
  const std::string png = read_text((d / "out" / "fit_curves.png").string());
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n"));
  EXPECT_GT(png.size(), 20000u);

  // k1_f bounded below its truth: the estimate ends on the bound, named in one message.
  const Cli bound = cli("fit " + (d / "fit.prm").string() +
                          " --set 'Fit/k1_f/Upper bound=0.008'"
                          " --set Fit/k1_f/Start=0.006 --set 'Fit/Max iterations=15'",
                        d);
  EXPECT_EQ(bound.status, 1);
  expect_contains(bound.err, {"fit.prm", "Fit/k1_f", "upper bound"});
  EXPECT_EQ(std::count(bound.err.begin(), bound.err.end(), '\n'), 1) << bound.err;

  // An FE model that cannot run (one Newton iteration per step): a message, status 3.
  std::ofstream(d / "fail.prm") << fibrin_case(d / "fibrin.csv",
                                               "  set Overrides = Newton/Max iterations=1\n");
  const Cli fail = cli("fit " + (d / "fail.prm").string() + " -o " + (d / "fail").string(), d);
  EXPECT_EQ(fail.status, 3);
  expect_contains(fail.err, {"sample 'fibrin'", "start values"});
  EXPECT_EQ(std::count(fail.err.begin(), fail.err.end(), '\n'), 1) << fail.err;
}
