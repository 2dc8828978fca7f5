/**
 * @file
 * Backward Euler and the variable-step BDF2 (base/time_integrator.h).
 */

#include <thrombosim/base/exceptions.h>
#include <thrombosim/base/time_integrator.h>

#include <string>

namespace thrombosim
{
  TimeIntegrator::TimeIntegrator(const unsigned int order)
    : max_order(order)
  {
    if (order != 1 && order != 2)
      throw InputError("Time/Integrator: order " + std::to_string(order) +
                       " is not one of 1 (backward Euler), 2 (BDF2)");
  }



  TimeIntegrator::Weights
  TimeIntegrator::weights(const double dt) const
  {
    Weights w;
    w.dt_eff = dt;
    if (max_order == 2 && st.steps >= 1)
      {
        const double omega = dt / st.dt_1;
        w.order            = 2;
        w.a_n              = (1. + omega) * (1. + omega) / (1. + 2. * omega);
        w.a_nm1            = omega * omega / (1. + 2. * omega);
        w.dt_eff           = dt * (1. + omega) / (1. + 2. * omega);
      }
    return w;
  }



  TimeIntegrator::Estimator
  TimeIntegrator::estimator(const double dt, const unsigned int trajectory) const
  {
    Estimator          e;
    const unsigned int p = weights(dt).order;
    if (trajectory < p + 1 || st.steps < p)
      return e; // too few solutions for a polynomial of the step's order
    // The nodes relative to t_n: t_n, t_{n-1}, t_{n-2}; the extrapolation to t_n + dt.
    const double tau[3] = {0., -st.dt_1, -st.dt_1 - st.dt_2};
    e.points            = p + 1;
    double node_product = 1.; // prod (t_{n+1} - tau_j)
    for (unsigned int j = 0; j < e.points; ++j)
      node_product *= dt - tau[j];
    for (unsigned int i = 0; i < e.points; ++i)
      {
        double c = 1.;
        for (unsigned int j = 0; j < e.points; ++j)
          if (j != i)
            c *= (dt - tau[j]) / (tau[i] - tau[j]);
        e.c[i] = c;
      }
    double C = 0., C_p = 0.;
    if (p == 1)
      {
        C   = 0.5 * dt * dt;
        C_p = node_product / 2.;
      }
    else
      {
        const double omega = dt / st.dt_1;
        C   = (1. + omega) * (1. + omega) * dt * dt * dt / (6. * omega * (1. + 2. * omega));
        C_p = node_product / 6.;
      }
    e.factor = C / (C + C_p);
    return e;
  }



  void
  TimeIntegrator::accepted(const double dt)
  {
    st.dt_2 = st.dt_1;
    st.dt_1 = dt;
    ++st.steps;
  }
} // namespace thrombosim
