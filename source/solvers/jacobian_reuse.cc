/**
 * @file
 * The parameters of Newton's Jacobian reuse (solvers/jacobian_reuse.h).
 */

#include <thrombosim/base/parameter_visitor.h>
#include <thrombosim/solvers/jacobian_reuse.h>

namespace thrombosim
{
  void
  JacobianReuse::parameters(ParameterVisitor &v)
  {
    v.choice<Scope>(
      "Jacobian reuse",
      scope,
      {{"never", Scope::never},
       {"within step", Scope::within_step},
       {"across steps", Scope::across_steps}},
      "never: the exact Jacobian, assembled and factorised every iteration; "
      "within step: each step's first Jacobian (and its factorisation) is kept "
      "while each update is at most Jacobian reuse contraction times the last, "
      "the iterate's Jacobian assembled and factorised when it is not or when a "
      "line search cuts the step (modified Newton); across steps: also from one step to the "
      "next. The convergence tests are the same. A restart does not keep a "
      "factorisation, so across steps it is not bit-identical (doc/performance.md "
      "has the timings).");
    v.real("Jacobian reuse contraction",
           max_contraction,
           0.,
           1.,
           "Jacobian reuse: the largest ratio of an update's norm to the last one's (per "
           "field, the fields not yet converged; dimensionless) under a kept Jacobian; above it "
           "the iterate's Jacobian is assembled and factorised.");
  }
} // namespace thrombosim
