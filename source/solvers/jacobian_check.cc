/**
 * @file
 * A Jacobian against its finite differences, block by block (solvers/jacobian_check.h).
 */

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <thrombosim/base/text.h>
#include <thrombosim/solvers/jacobian_check.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace thrombosim
{
  double
  jacobian_block_error(const dealii::FullMatrix<double> &K,
                       const dealii::FullMatrix<double> &KFD,
                       const std::vector<unsigned char> &field_of,
                       const std::vector<std::string>   &names,
                       std::string                      *report)
  {
    // Per field-pair block, so that a small block (the dt-scaled flow terms) is held to the
    // same relative standard as the stiffness. Each block is measured against the larger of
    // its analytic and its finite-difference norm, so that a coupling left out of the assembly
    // (a block zero analytically, not by differences) has error 1. The differences' round-off
    // is about eps |R| / h = 1e-10 of the row field's largest entry (measured: 4e-11, the
    // smallest block of the tests, 1.6e-3 of its row, agrees to 2.5e-8 of itself), so a block
    // is measured against at least 1e-3 of its row's largest entry: there round-off is 1e-7
    // of the norm, and a block that should be there is seen down to 1e-9 of its row (1e-6 of
    // 1e-3).
    const unsigned int n        = K.m();
    const unsigned int n_fields = names.size();
    using Blocks                = std::vector<std::vector<double>>;
    Blocks kmax(n_fields, std::vector<double>(n_fields, 0.)), fdmax = kmax, err = kmax;
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        {
          const unsigned int a = field_of[i], b = field_of[j];
          kmax[a][b]  = std::max(kmax[a][b], std::abs(K(i, j)));
          fdmax[a][b] = std::max(fdmax[a][b], std::abs(KFD(i, j)));
          err[a][b]   = std::max(err[a][b], std::abs(K(i, j) - KFD(i, j)));
        }
    double             worst = 0.;
    std::ostringstream table;
    for (unsigned int a = 0; a < n_fields; ++a)
      {
        double row = 0.;
        for (unsigned int b = 0; b < n_fields; ++b)
          row = std::max({row, kmax[a][b], fdmax[a][b]});
        for (unsigned int b = 0; b < n_fields; ++b)
          {
            const double norm = std::max({kmax[a][b], fdmax[a][b], 1e-3 * row});
            const double e    = norm > 0. ? err[a][b] / norm : 0.;
            worst             = std::max(worst, e);
            table << "  " << names[a] << "-" << names[b] << ": max|K| " << scientific(kmax[a][b])
                  << ", max|K_FD| " << scientific(fdmax[a][b]) << ", error " << scientific(e)
                  << "\n";
          }
      }
    if (report != nullptr)
      *report = table.str();
    return worst;
  }



  namespace jacobian_check
  {
    void
    perturb(Vector &x, const double perturbation)
    {
      std::mt19937                           gen(42);
      std::uniform_real_distribution<double> dist(-1., 1.);
      for (const auto i : x.locally_owned_elements())
        x[i] += perturbation * dist(gen) * std::max(1e-3, std::abs(x[i]));
      x.compress(dealii::VectorOperation::insert);
    }



    dealii::FullMatrix<double>
    finite_differences(const Vector &x, const Rhs &rhs)
    {
      const unsigned int         n = x.size();
      dealii::FullMatrix<double> K_fd(n, n);
      Vector                     rp(x.locally_owned_elements(), x.get_mpi_communicator()), rm(rp);
      for (unsigned int j = 0; j < n; ++j)
        {
          const double h = 1e-6 * std::max(1e-3, std::abs(x[j]));
          Vector       s(x);
          s[j] += h;
          s.compress(dealii::VectorOperation::insert);
          rhs(s, rp);
          s[j] -= 2 * h;
          s.compress(dealii::VectorOperation::insert);
          rhs(s, rm);
          // rhs = -R
          for (unsigned int i = 0; i < n; ++i)
            K_fd(i, j) = -(rp[i] - rm[i]) / (2 * h);
        }
      return K_fd;
    }



    dealii::FullMatrix<double>
    dense(const dealii::TrilinosWrappers::SparseMatrix &K)
    {
      dealii::FullMatrix<double> D(K.m(), K.n());
      for (unsigned int i = 0; i < K.m(); ++i)
        for (auto it = K.begin(i); it != K.end(i); ++it)
          D(i, it->column()) = it->value();
      return D;
    }



    double
    error(const dealii::TrilinosWrappers::SparseMatrix &K,
          const Vector                                 &x,
          const Rhs                                    &rhs,
          const std::vector<unsigned char>             &field_of,
          const std::vector<std::string>               &names,
          std::string                                  *report)
    {
      AssertThrow(dealii::Utilities::MPI::n_mpi_processes(x.get_mpi_communicator()) == 1,
                  dealii::ExcMessage("the Jacobian check runs on one rank"));
      return jacobian_block_error(dense(K), finite_differences(x, rhs), field_of, names, report);
    }
  } // namespace jacobian_check
} // namespace thrombosim
