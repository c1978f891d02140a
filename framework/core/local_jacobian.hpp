// The exact local Jacobian of one component, by forward-mode dual numbers.
#pragma once

#include <algorithm>
#include <tuple>
#include <utility>
#include <vector>

#include "framework/core/component.hpp"

namespace hpsim {

// Evaluates dF/dy + cj dF/dy' of `component` at local values (y, yp) with its variables
// in groups, one dual lane a group: seeding y_j with 1 and y'_j with cj in the lane of
// j's group gives, in row i, the sum of that entry over the group's variables, and
// add(row, group, value) receives it. Groups whose variables share no row of the
// structure (a column colouring) give each entry alone in fewer passes. `group_of_var`
// null: each variable is its own group. Groups are taken kWidth at a time. The buffers
// are scratch space of at least layout.num_vars() / num_rows() elements.
template <class D, class Add>
void evaluate_grouped_local_jacobian(const Component& component, const LocalLayout& layout,
                                     double t, const double* y, const double* yp,
                                     const double* modes, double cj, const int* group_of_var,
                                     int num_groups, std::vector<D>& ys, std::vector<D>& yps,
                                     std::vector<D>& rs, Add&& add, double settling_damping) {
  constexpr int kWidth = static_cast<int>(std::tuple_size_v<decltype(D::derivative)>);
  const int num_vars = layout.num_vars();
  const int num_rows = layout.num_rows();
  for (int start = 0; start < num_groups; start += kWidth) {
    const int width = std::min(kWidth, num_groups - start);
    for (int j = 0; j < num_vars; ++j) {
      ys[j] = D(y[j]);
      yps[j] = D(yp[j]);
      const int lane = (group_of_var != nullptr ? group_of_var[j] : j) - start;
      if (lane >= 0 && lane < width) {
        ys[j].derivative[lane] = 1.0;
        yps[j].derivative[lane] = cj;
      }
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

// The same with every variable in a group of its own: add(row, var, value) gets every
// entry, whatever the structure says.
template <class D, class Add>
void evaluate_local_jacobian(const Component& component, const LocalLayout& layout, double t,
                             const double* y, const double* yp, const double* modes, double cj,
                             std::vector<D>& ys, std::vector<D>& yps, std::vector<D>& rs, Add&& add,
                             double settling_damping = 0.0) {
  evaluate_grouped_local_jacobian(component, layout, t, y, yp, modes, cj, nullptr,
                                  layout.num_vars(), ys, yps, rs, std::forward<Add>(add),
                                  settling_damping);
}

}  // namespace hpsim
