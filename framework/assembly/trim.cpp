#include "framework/assembly/trim.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <limits>

#include "framework/core/registry.hpp"

namespace hpsim {

namespace {

// Gives a component the parameter values it was built with, some reals replaced.
class ReplayReader final : public ParameterReader {
 public:
  ReplayReader(const Model& model, const ComponentInstance& instance,
               const std::vector<std::pair<int, double>>& reals)
      : model_(model), instance_(instance), reals_(reals) {}

  std::optional<ParameterValue> read(const ParameterSpec& spec) override {
    const Declaration& built = instance_.component->declaration();
    const int index = built.find_parameter(spec.name);
    if (index < 0) return std::nullopt;
    ParameterValue value = built.parameter_values[index];
    for (const auto& [parameter, real] : reals_) {
      if (parameter == index) value.real = real;
    }
    return value;
  }

  const Fluid& fluid() const override { return model_.fluid; }

  std::string resolve_path(const std::string& text) const override {
    const std::filesystem::path path(text);
    if (path.is_absolute()) return text;
    return (std::filesystem::path(instance_.location.file).parent_path() / path)
        .lexically_normal()
        .string();
  }

  [[noreturn]] void fail(const std::string& parameter, const std::string& message) override {
    throw ModelError(
        instance_.location,
        fmt::format("component '{}' ({}): {}{}", instance_.name, instance_.type->name,
                    parameter.empty() ? "" : "parameter '" + parameter + "': ", message));
  }

 private:
  const Model& model_;
  const ComponentInstance& instance_;
  const std::vector<std::pair<int, double>>& reals_;
};

}  // namespace

std::unique_ptr<Component> rebuild_component(const Model& model, int index,
                                             const std::vector<std::pair<int, double>>& reals) {
  const ComponentInstance& instance = model.components.at(index);
  ReplayReader reader(model, instance, reals);
  return construct_component(*instance.type, reader);
}

TrimParameters::TrimParameters(const Model& model) : model_(model) {
  for (std::size_t k = 0; k < model.trim.unknowns.size(); ++k) {
    const TrimUnknown& unknown = model.trim.unknowns[k];
    start_.push_back(unknown.value);
    components_of_.emplace_back();
    for (const TrimEffect& effect : unknown.effects) {
      auto reached = std::find_if(reached_.begin(), reached_.end(), [&](const Reached& r) {
        return r.component == effect.component;
      });
      if (reached == reached_.end()) {
        reached_.push_back(Reached{effect.component, {}, {}, {}});
        reached = reached_.end() - 1;
      }
      auto parameter = std::find_if(reached->base.begin(), reached->base.end(),
                                    [&](const auto& p) { return p.first == effect.parameter; });
      if (parameter == reached->base.end()) {
        const Declaration& declaration =
            model.components[effect.component].component->declaration();
        reached->base.emplace_back(effect.parameter,
                                   declaration.parameter_values[effect.parameter].real);
        // Not yet applied: the first apply() rebuilds, whatever the system holds.
        reached->applied.push_back(std::numeric_limits<double>::quiet_NaN());
        reached->slopes.emplace_back();
        parameter = reached->base.end() - 1;
      }
      reached->slopes[parameter - reached->base.begin()].emplace_back(k, effect.slope);
      if (std::find(components_of_[k].begin(), components_of_[k].end(), effect.component) ==
          components_of_[k].end()) {
        components_of_[k].push_back(effect.component);
      }
    }
  }
}

void TrimParameters::apply(System& system, const std::vector<double>& values) {
  for (Reached& reached : reached_) {
    std::vector<std::pair<int, double>> reals;
    bool changed = false;
    for (std::size_t p = 0; p < reached.base.size(); ++p) {
      double value = reached.base[p].second;
      for (const auto& [k, slope] : reached.slopes[p]) value += slope * (values[k] - start_[k]);
      reals.emplace_back(reached.base[p].first, value);
      changed = changed || value != reached.applied[p];
    }
    if (!changed) continue;
    system.replace_component(reached.component,
                             rebuild_component(model_, reached.component, reals));
    for (std::size_t p = 0; p < reals.size(); ++p) reached.applied[p] = reals[p].second;
  }
}

}  // namespace hpsim
