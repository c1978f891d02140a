// What IDA calls back into during a run (solvers/integrator.hpp): the residual, the
// Jacobian, the zero crossings and the error handler, and the data they share with the
// integrator. Internal to the library.
#pragma once

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include <chrono>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "framework/assembly/system.hpp"

namespace hpsim::solvers_detail {

// Which entries of the assembled pattern have been nonzero in some Jacobian of the run:
// the pattern is what the structure detection proves can be nonzero, this is what was.
class EverNonzero {
 public:
  void track(const System& system);
  // After the pattern grew, the entries seen so far move to their places in the new one.
  void follow_growth(const System& system);
  void record(const std::vector<double>& values);
  std::size_t count() const;

 private:
  std::vector<std::int64_t> column_starts_, row_indices_;
  std::vector<char> seen_;
};

struct CallbackData {
  System* system = nullptr;
  std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();
  double max_wall = 0.0;  // s; 0: no limit
  long residuals = 0;
  bool sparse = true;
  std::vector<double> sparse_values;  // the Jacobian's CSC values, as System gives them
  SUNLinearSolver solver = nullptr;   // KLU, told when the pattern grows; not owned
  int pattern_version = 0;            // of the pattern the matrix was made for
  EverNonzero ever_nonzero;
  // IDA is C: what a callback throws is kept here, and the integrator rethrows it.
  std::exception_ptr exception;
  std::string last_ida_message;
};

// Throws when the run is over its wall-time limit or has been interrupted.
void check_limits(const CallbackData& data, double t);

// The callbacks, each given the CallbackData as IDA's user data.
int residual_callback(sunrealtype t, N_Vector y, N_Vector yp, N_Vector r, void* user);
int jacobian_callback(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector r,
                      SUNMatrix jacobian, void* user, N_Vector, N_Vector, N_Vector);
int zero_crossing_callback(sunrealtype t, N_Vector y, N_Vector yp, sunrealtype* g, void* user);
void error_handler(int code, const char* module, const char* function, char* message, void* user);

}  // namespace hpsim::solvers_detail
