// KINSOL on a RestProblem (solvers/rest_problem.hpp): the callbacks, the scaling, the
// linear solver. Internal to the library.
#pragma once

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include <exception>
#include <string>

#include "solvers/rest_problem.hpp"

namespace hpsim::solvers_detail {

class RestSolver {
 public:
  // `stage` ("during the static-equilibrium solve") says where an interruption came.
  RestSolver(RestProblem& problem, const char* stage) : problem_(problem), stage_(stage) {}

  struct Outcome {
    int flag = 0;
    long iterations = 0;
    double residual_norm = 0.0;
    std::string kinsol_message;
  };

  // Solves from the problem's current unknowns; leaves them at the last iterate. What a
  // component throws in KINSOL's callbacks is rethrown here, after KINSOL has returned.
  Outcome solve();

 private:
  static int residual_callback(N_Vector u, N_Vector f, void* user);
  static int jacobian_callback(N_Vector u, N_Vector, SUNMatrix jacobian, void* user, N_Vector,
                               N_Vector);
  static void error_handler(int code, const char* module, const char* function, char* message,
                            void* user);

  RestProblem& problem_;
  const char* stage_;
  std::exception_ptr exception_;
  std::string last_message_;
  SUNLinearSolver sparse_solver_ = nullptr;  // KLU, told when the pattern grows; not owned
  int matrix_pattern_ = -1;
};

}  // namespace hpsim::solvers_detail
