// The exact local Jacobian of one component, by forward-mode dual numbers.
#pragma once

#include <algorithm>
#include <tuple>
#include <vector>

#include "framework/component.hpp"

namespace hpsim {

// Evaluates dF/dy + cj dF/dy' of `component` at local values (y, yp) and passes each
// entry to add(row, var, value). Seeding y_j with 1 and y'_j with cj in the same lane
// gives that sum directly; variables are taken kWidth at a time. The buffers are
// scratch space of at least layout.num_vars() / num_rows() elements.
template <class D, class Add>
void evaluate_local_jacobian(const Component& component, const LocalLayout& layout, double t,
                             const double* y, const double* yp, const double* modes, double cj,
                             std::vector<D>& ys, std::vector<D>& yps, std::vector<D>& rs, Add&& add,
                             double settling_damping = 0.0) {
  constexpr int kWidth = static_cast<int>(std::tuple_size_v<decltype(D::derivative)>);
  const int num_vars = layout.num_vars();
  const int num_rows = layout.num_rows();
  for (int start = 0; start < num_vars; start += kWidth) {
    const int width = std::min(kWidth, num_vars - start);
    for (int j = 0; j < num_vars; ++j) {
      ys[j] = D(y[j]);
      yps[j] = D(yp[j]);
    }
    for (int k = 0; k < width; ++k) {
      ys[start + k].derivative[k] = 1.0;
      yps[start + k].derivative[k] = cj;
    }
    for (int i = 0; i < num_rows; ++i) rs[i] = D(0.0);
    Equations<D> equations(layout, t, ys.data(), yps.data(), rs.data(), modes, nullptr);
    equations.set_settling_damping(settling_damping);
    component.evaluate(equations);
    for (int i = 0; i < num_rows; ++i) {
      for (int k = 0; k < width; ++k) add(i, start + k, rs[i].derivative[k]);
    }
  }
}

}  // namespace hpsim
