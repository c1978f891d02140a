// The parameters of a trim (Model::trim, docs/netlist-format.md) applied to a System.
//
// A trim unknown is a parameter of a netlist file; the loader found which component
// parameters it reaches and how (TrimUnknown::effects: each is linear in the unknowns).
// Giving the unknowns other values rebuilds those components from the parameter values
// they were built with (Declaration::parameter_values), the reached ones changed, and puts
// them in the System in place of the old ones.
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/core/model.hpp"

namespace hpsim {

// Component `index` of `model` built again with the real parameters `reals` (parameter
// index, value in SI) replaced. Throws ModelError, located at the component, when its
// type refuses the values (out of bounds).
std::unique_ptr<Component> rebuild_component(const Model& model, int index,
                                             const std::vector<std::pair<int, double>>& reals);

class TrimParameters {
 public:
  explicit TrimParameters(const Model& model);

  std::size_t size() const { return start_.size(); }
  // The unknowns' values as loaded, in SI.
  const std::vector<double>& start_values() const { return start_; }
  // The components unknown `k` acts on.
  const std::vector<int>& components_of(std::size_t k) const { return components_of_[k]; }
  // Rebuilds, for the unknowns at `values`, each component whose parameters differ from
  // what `system` has, and puts it in the system.
  void apply(System& system, const std::vector<double>& values);

 private:
  struct Reached {
    int component = -1;
    std::vector<std::pair<int, double>> base;  // parameter index, value as loaded
    std::vector<std::vector<std::pair<std::size_t, double>>>
        slopes;                   // per parameter: unknown, slope
    std::vector<double> applied;  // the values the system's component has now
  };

  const Model& model_;
  std::vector<double> start_;
  std::vector<std::vector<int>> components_of_;
  std::vector<Reached> reached_;
};

}  // namespace hpsim
