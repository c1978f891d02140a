// Owners of the SUNDIALS objects the solvers create, so that an early return or an
// exception (a component's, carried out of a callback and rethrown) frees them.
//
// Each is a std::unique_ptr whose deleter is the object's SUNDIALS free function. An owner
// holding nullptr frees nothing, so a failed create needs no special case. SUNDIALS objects
// refer to one another without owning: IDA and KINSOL memory use the linear solver, the
// matrix and the vectors given to them, and every object uses its context. Declare the
// owners in the order context, vectors, matrix, linear solver, solver memory: they are
// destroyed in reverse, the solver memory first and the context last.
#pragma once

#include <ida/ida.h>
#include <kinsol/kinsol.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include <memory>
#include <type_traits>

namespace hpsim {

namespace sundials_deleters {

struct Context {
  void operator()(SUNContext context) const { SUNContext_Free(&context); }
};
struct Vector {
  void operator()(N_Vector vector) const { N_VDestroy(vector); }
};
struct Matrix {
  void operator()(SUNMatrix matrix) const { SUNMatDestroy(matrix); }
};
struct LinearSolver {
  void operator()(SUNLinearSolver solver) const { SUNLinSolFree(solver); }
};
struct IdaMemory {
  void operator()(void* memory) const { IDAFree(&memory); }
};
struct KinsolMemory {
  void operator()(void* memory) const { KINFree(&memory); }
};

}  // namespace sundials_deleters

using UniqueContext =
    std::unique_ptr<std::remove_pointer_t<SUNContext>, sundials_deleters::Context>;
using UniqueVector = std::unique_ptr<std::remove_pointer_t<N_Vector>, sundials_deleters::Vector>;
using UniqueMatrix = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, sundials_deleters::Matrix>;
using UniqueLinearSolver =
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, sundials_deleters::LinearSolver>;
// IDA and KINSOL memory are both void*: distinct types keep each with its own free.
using UniqueIdaMemory = std::unique_ptr<void, sundials_deleters::IdaMemory>;
using UniqueKinsolMemory = std::unique_ptr<void, sundials_deleters::KinsolMemory>;

// SUNContext_Create hands its context back through a pointer: `context` owns it after,
// also when the flag (returned) says it failed and left it null.
inline int create_context(UniqueContext& context) {
  SUNContext created = nullptr;
  const int flag = SUNContext_Create(nullptr, &created);
  context.reset(created);
  return flag;
}

}  // namespace hpsim
