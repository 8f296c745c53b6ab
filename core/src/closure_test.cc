#include "fcgrasp/closure_test.h"

#include <Eigen/LU>

#include "fcgrasp/tolerances.h"
#include "format.h"

namespace fcgrasp {

SufficientClosureTest::SufficientClosureTest(const WrenchBasis& basis) {
  if (!(basis.quality >= kMinBasisQuality)) {
    internal::ThrowInvalid("basis quality ", basis.quality, " is below ", kMinBasisQuality,
                           ": the basis is singular (aligned contacts?)");
  }
  basis_ = basis.vectors;
  inverse_ = basis.vectors.partialPivLu().inverse();
}

SufficientTestResult SufficientClosureTest::Test(const Wrench& gamma) const {
  const Wrench beta = inverse_ * gamma;
  const double largest = beta.cwiseAbs().maxCoeff();
  SufficientTestResult result;
  result.force_closure = AcceptsCoordinates(beta);
  result.margin = largest > 0.0 ? -beta.maxCoeff() / largest : 0.0;
  return result;
}

bool SufficientClosureTest::Confirms(const Wrench& gamma) const {
  return AcceptsCoordinates(basis_.partialPivLu().solve(gamma));
}

}  // namespace fcgrasp
