// Dense direct linear solver for CVODE's Newton iteration, on Eigen's partial-pivoting LU.
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

// The sim sources are compiled with -UNDEBUG (Simbody layout, see CMakeLists.txt):
// keep Eigen's run-time asserts off as in every other translation unit.
#define EIGEN_NO_DEBUG
#include <Eigen/LU>

#include <cstring>

#include "simulator_impl.hpp"

namespace pronk::sim::detail {

namespace {
/// Dense direct SUNLinearSolver backed by Eigen's partial-pivoting LU (vectorised;
/// the n = 40 Newton matrix is factored/solved ~5x faster than SUNDIALS' scalar
/// denseGETRF/GETRS, which were ~12 % of the run time). Same algorithm (LU with
/// row pivoting) as SUNLinSol_Dense; CVODE forms M = I - gamma J in the dense A.
struct EigenLuContent {
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  int n = 0;
  sunindextype last_flag = 0;
};

}  // namespace

SUNLinearSolver newEigenDenseSolver(int n, SUNContext ctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  auto* c = new EigenLuContent;
  c->n = n;
  c->lu = Eigen::PartialPivLU<Eigen::MatrixXd>(n);
  S->content = c;
  S->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  S->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  S->ops->initialize = [](SUNLinearSolver) { return static_cast<int>(SUNLS_SUCCESS); };
  S->ops->setup = [](SUNLinearSolver LS, SUNMatrix A) {
    auto* c = static_cast<EigenLuContent*>(LS->content);
    c->lu.compute(Eigen::Map<const Eigen::MatrixXd>(SUNDenseMatrix_Data(A), c->n, c->n));
    const auto d = c->lu.matrixLU().diagonal();
    for (int i = 0; i < c->n; ++i) {
      if (d[i] == 0.0 || !std::isfinite(d[i])) {
        c->last_flag = i + 1;
        return static_cast<int>(SUNLS_LUFACT_FAIL);  // recoverable: CVODE retries with smaller h
      }
    }
    c->last_flag = 0;
    return static_cast<int>(SUNLS_SUCCESS);
  };
  S->ops->solve = [](SUNLinearSolver LS, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    auto* c = static_cast<EigenLuContent*>(LS->content);
    Eigen::Map<Eigen::VectorXd> xv(N_VGetArrayPointer(x), c->n);
    xv = c->lu.solve(Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(b), c->n));
    return static_cast<int>(SUNLS_SUCCESS);
  };
  S->ops->lastflag = [](SUNLinearSolver LS) {
    return static_cast<EigenLuContent*>(LS->content)->last_flag;
  };
  S->ops->free = [](SUNLinearSolver LS) {
    if (!LS) return static_cast<int>(SUNLS_SUCCESS);
    delete static_cast<EigenLuContent*>(LS->content);
    LS->content = nullptr;
    SUNLinSolFreeEmpty(LS);
    return static_cast<int>(SUNLS_SUCCESS);
  };
  return S;
}

}  // namespace pronk::sim::detail
