#include "framework/core/component.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "framework/core/registry.hpp"
#include "framework/core/units.hpp"

namespace hpsim {

bool Bounds::contains(double v) const {
  if (std::isnan(v)) return false;
  const bool above_lower = lower_open ? v > lower : v >= lower;
  const bool below_upper = upper_open ? v < upper : v <= upper;
  return above_lower && below_upper;
}

std::string Bounds::to_string(std::string_view unit) const {
  const std::string suffix = (unit.empty() || unit == "1") ? "" : fmt::format(" {}", unit);
  const bool has_lower = std::isfinite(lower);
  const bool has_upper = std::isfinite(upper);
  if (has_lower && has_upper) {
    return fmt::format("in {}{:g}, {:g}{}{}", lower_open ? "(" : "[", lower, upper,
                       upper_open ? ")" : "]", suffix);
  }
  if (has_lower) return fmt::format("{} {:g}{}", lower_open ? ">" : ">=", lower, suffix);
  if (has_upper) return fmt::format("{} {:g}{}", upper_open ? "<" : "<=", upper, suffix);
  return {};
}

namespace {
template <class Specs>
int find_by_name(const Specs& specs, std::string_view name) {
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (specs[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// A value inside `bounds` for a required parameter while only describing.
double placeholder_inside(const Bounds& bounds) {
  double value = 1.0;
  if (std::isfinite(bounds.lower) && value <= bounds.lower) value = bounds.lower + 1.0;
  if (std::isfinite(bounds.upper) && value >= bounds.upper) {
    value = std::isfinite(bounds.lower) ? 0.5 * (bounds.lower + bounds.upper) : bounds.upper - 1.0;
  }
  return value;
}

std::string unit_suffix(const std::string& unit) {
  return (unit.empty() || unit == "1") ? "" : " " + unit;
}

PortSpec port_spec(const std::string& name, Domain domain, PortDirection direction,
                   const std::string& description) {
  PortSpec spec;
  spec.name = name;
  spec.domain = domain;
  spec.direction = direction;
  spec.description = description;
  return spec;
}

}  // namespace

int Declaration::find_port(std::string_view name) const { return find_by_name(ports, name); }
int Declaration::find_variable(std::string_view name) const {
  return find_by_name(variables, name);
}
int Declaration::find_observable(std::string_view name) const {
  return find_by_name(observables, name);
}
int Declaration::find_parameter(std::string_view name) const {
  return find_by_name(parameters, name);
}

std::string Declaration::range_subject(const RangeSpec& range) const {
  switch (range.target) {
    case RangeSpec::Target::kPort:
      return fmt::format("{} at port {}", domain_info(ports[range.index].domain).across_name,
                         ports[range.index].name);
    case RangeSpec::Target::kVariable:
      return variables[range.index].name;
    case RangeSpec::Target::kObservable:
      break;
  }
  return observables[range.index].name;
}

std::string PortSpec::across_unit() const {
  if (domain != Domain::kSignal) return std::string(domain_info(domain).across_unit);
  return unit.empty() ? "1" : unit;
}

std::string Declaration::range_unit(const RangeSpec& range) const {
  switch (range.target) {
    case RangeSpec::Target::kPort:
      return ports[range.index].across_unit();
    case RangeSpec::Target::kVariable:
      return variables[range.index].unit;
    case RangeSpec::Target::kObservable:
      break;
  }
  return observables[range.index].unit;
}

ParameterValue Builder::read_or_default(ParameterSpec spec,
                                        const std::optional<ParameterValue>& fallback) {
  if (declaration_.find_parameter(spec.name) >= 0) {
    throw std::logic_error(fmt::format("parameter '{}' declared twice", spec.name));
  }
  spec.required = !fallback.has_value();
  declaration_.parameters.push_back(spec);
  const std::optional<ParameterValue> given = reader_.read(spec);
  ParameterValue value;
  if (given) {
    value = *given;
  } else if (fallback) {
    value = *fallback;
  } else if (reader_.describing()) {
    value.real = placeholder_inside(spec.bounds);
    value.integer = static_cast<long long>(placeholder_inside(spec.bounds));
    value.list = {0.0, 1.0};
    if (!spec.choices.empty()) value.text = spec.choices.front();
  } else {
    reader_.fail(spec.name, fmt::format("missing required parameter '{}' ({}{})", spec.name,
                                        spec.description, unit_suffix(spec.unit)));
  }
  if (reader_.describing()) {
    declaration_.parameter_values.push_back(value);
    return value;
  }
  switch (spec.kind) {
    case ParameterKind::kReal:
      check_bounds(spec, value.real);
      break;
    case ParameterKind::kInteger:
      check_bounds(spec, static_cast<double>(value.integer));
      break;
    case ParameterKind::kRealList:
      for (double element : value.list) check_bounds(spec, element);
      break;
    case ParameterKind::kChoice:
      if (std::find(spec.choices.begin(), spec.choices.end(), value.text) == spec.choices.end()) {
        std::string options;
        for (const auto& c : spec.choices) options += (options.empty() ? "" : ", ") + c;
        reader_.fail(spec.name, fmt::format("'{}' is not one of: {}", value.text, options));
      }
      break;
    case ParameterKind::kBoolean:
    case ParameterKind::kText:
      break;
  }
  declaration_.parameter_values.push_back(value);
  return value;
}

void Builder::check_bounds(const ParameterSpec& spec, double value) {
  if (spec.bounds.contains(value)) return;
  // An integer in full: 123456789 rather than 1.23457e+08.
  const std::string shown = spec.kind == ParameterKind::kInteger
                                ? std::to_string(static_cast<long long>(value))
                                : fmt::format("{:g}", value);
  reader_.fail(spec.name, fmt::format("value {}{} is out of bounds: must be {}", shown,
                                      unit_suffix(spec.unit), spec.bounds.to_string(spec.unit)));
}

double Builder::real(const std::string& name, const std::string& unit,
                     std::optional<double> default_value, Bounds bounds,
                     const std::string& description) {
  ParameterSpec spec{name, ParameterKind::kReal, unit, description, false, "", bounds, {}, {}};
  std::optional<ParameterValue> fallback;
  if (default_value) {
    spec.default_text = fmt::format("{:g}{}", *default_value, unit_suffix(unit));
    fallback = ParameterValue{};
    fallback->real = *default_value;
  }
  return read_or_default(std::move(spec), fallback).real;
}

void Builder::default_shown_as(const std::string& parameter, const std::string& text) {
  const int index = declaration_.find_parameter(parameter);
  if (index < 0) throw std::logic_error(fmt::format("parameter '{}' is not declared", parameter));
  declaration_.parameters[static_cast<std::size_t>(index)].default_text = text;
}

double Builder::fluid_real(const std::string& name, const std::string& fluid_key,
                           const std::string& unit, Bounds bounds, const std::string& description) {
  const std::optional<double> fluid_value = reader_.fluid().get(fluid_key);
  if (!fluid_value) throw std::logic_error("unknown fluid property " + fluid_key);
  ParameterSpec spec{name,     ParameterKind::kReal, unit,   description,
                     false,    "fluid." + fluid_key, bounds, {},
                     fluid_key};
  ParameterValue fallback;
  fallback.real = *fluid_value;
  return read_or_default(std::move(spec), fallback).real;
}

long long Builder::integer(const std::string& name, std::optional<long long> default_value,
                           Bounds bounds, const std::string& description) {
  ParameterSpec spec{name, ParameterKind::kInteger, "", description, false, "", bounds, {}, {}};
  std::optional<ParameterValue> fallback;
  if (default_value) {
    spec.default_text = std::to_string(*default_value);
    fallback = ParameterValue{};
    fallback->integer = *default_value;
  }
  return read_or_default(std::move(spec), fallback).integer;
}

bool Builder::boolean(const std::string& name, bool default_value, const std::string& description) {
  ParameterSpec spec{name,  ParameterKind::kBoolean,          "", description,
                     false, default_value ? "true" : "false", {}, {},
                     {}};
  ParameterValue fallback;
  fallback.boolean = default_value;
  return read_or_default(std::move(spec), fallback).boolean;
}

std::string Builder::choice(const std::string& name, const std::vector<std::string>& choices,
                            std::optional<std::string> default_value,
                            const std::string& description) {
  ParameterSpec spec{name, ParameterKind::kChoice, "", description, false, "", {}, choices, {}};
  std::optional<ParameterValue> fallback;
  if (default_value) {
    spec.default_text = *default_value;
    fallback = ParameterValue{};
    fallback->text = *default_value;
  }
  return read_or_default(std::move(spec), fallback).text;
}

std::string Builder::text(const std::string& name, std::optional<std::string> default_value,
                          const std::string& description) {
  ParameterSpec spec{name, ParameterKind::kText, "", description, false, "", {}, {}, {}};
  std::optional<ParameterValue> fallback;
  if (default_value) {
    spec.default_text = *default_value;
    fallback = ParameterValue{};
    fallback->text = *default_value;
  }
  return read_or_default(std::move(spec), fallback).text;
}

std::string Builder::unit_name(const std::string& name, const std::string& description) {
  const std::string unit = text(name, "none", description);
  if (unit == "none") return "";
  if (reader_.describing()) return unit;
  try {
    parse_unit(unit);
  } catch (const UnitError& error) {
    reader_.fail(name, fmt::format("'{}' is not a unit: {}", unit, error.what()));
  }
  return unit;
}

std::string Builder::file_path(const std::string& name, const std::string& description) {
  return reader_.resolve_path(text(name, std::nullopt, description));
}

std::vector<double> Builder::real_list(const std::string& name, const std::string& unit,
                                       std::optional<std::vector<double>> default_value,
                                       Bounds bounds, const std::string& description) {
  ParameterSpec spec{name, ParameterKind::kRealList, unit, description, false, "", bounds, {}, {}};
  std::optional<ParameterValue> fallback;
  if (default_value) {
    spec.default_text = default_value->empty() ? "[]" : "[...]";
    fallback = ParameterValue{};
    fallback->list = *default_value;
  }
  return read_or_default(std::move(spec), fallback).list;
}

void Builder::check_name_free(const std::string& name) {
  if (declaration_.find_port(name) >= 0 || declaration_.find_variable(name) >= 0 ||
      declaration_.find_observable(name) >= 0) {
    throw std::logic_error(
        fmt::format("'{}' declared twice (ports, variables and observables "
                    "share one name space)",
                    name));
  }
}

PortId Builder::port(const std::string& name, Domain domain, const std::string& description) {
  if (domain == Domain::kSignal) throw std::logic_error("use signal_input/signal_output");
  check_name_free(name);
  declaration_.ports.push_back(port_spec(name, domain, PortDirection::kAcausal, description));
  return PortId{static_cast<int>(declaration_.ports.size()) - 1};
}

PortId Builder::signal_input(const std::string& name, const std::string& description,
                             bool optional) {
  check_name_free(name);
  PortSpec spec = port_spec(name, Domain::kSignal, PortDirection::kInput, description);
  spec.optional = optional;
  declaration_.ports.push_back(std::move(spec));
  return PortId{static_cast<int>(declaration_.ports.size()) - 1};
}

PortId Builder::signal_output(const std::string& name, const std::string& description) {
  check_name_free(name);
  declaration_.ports.push_back(
      port_spec(name, Domain::kSignal, PortDirection::kOutput, description));
  return PortId{static_cast<int>(declaration_.ports.size()) - 1};
}

void Builder::signal_unit(PortId port, const std::string& unit) {
  PortSpec& spec = declaration_.ports.at(port.index);
  if (spec.domain != Domain::kSignal) throw std::logic_error("a unit is for signal ports");
  try {
    spec.unit = unit.empty() ? "" : si_unit(unit);
  } catch (const UnitError& error) {
    throw std::logic_error(fmt::format("port '{}': unit '{}': {}", spec.name, unit, error.what()));
  }
}

void Builder::uses_across_derivative(PortId port) {
  declaration_.ports.at(port.index).derivative_used = true;
}
void Builder::imposes_across(PortId port) {
  declaration_.ports.at(port.index).imposes_across = true;
}
void Builder::across_start(PortId port, double start) {
  declaration_.ports.at(port.index).start = start;
}
void Builder::connect_internally(PortId a, PortId b) {
  if (declaration_.ports.at(a.index).domain != declaration_.ports.at(b.index).domain) {
    throw std::logic_error("internally connected ports must share a domain");
  }
  declaration_.internal_connections.emplace_back(a.index, b.index);
}

void Builder::across_nominal(PortId port, double nominal) {
  declaration_.ports.at(port.index).nominal = nominal;
}

VarId Builder::differential(const std::string& name, const std::string& unit, double start,
                            double nominal, const std::string& description) {
  check_name_free(name);
  declaration_.variables.push_back(VariableSpec{name, unit, description, true, start, nominal});
  return VarId{static_cast<int>(declaration_.variables.size()) - 1};
}

VarId Builder::algebraic(const std::string& name, const std::string& unit, double guess,
                         double nominal, const std::string& description) {
  check_name_free(name);
  declaration_.variables.push_back(VariableSpec{name, unit, description, false, guess, nominal});
  return VarId{static_cast<int>(declaration_.variables.size()) - 1};
}

ObservableId Builder::observable(const std::string& name, const std::string& unit,
                                 const std::string& description) {
  check_name_free(name);
  declaration_.observables.push_back(NamedSpec{name, unit, description});
  return ObservableId{static_cast<int>(declaration_.observables.size()) - 1};
}

ModeId Builder::mode(const std::string& name, double initial, const std::string& description) {
  declaration_.modes.push_back(ModeSpec{name, initial, description});
  return ModeId{static_cast<int>(declaration_.modes.size()) - 1};
}

void Builder::range(PortId port, Bounds bounds, double tolerance, const std::string& description,
                    const std::string& bounds_text) {
  declaration_.ranges.push_back(
      RangeSpec{RangeSpec::Target::kPort, port.index, bounds, tolerance, description, bounds_text});
}

void Builder::range(VarId var, Bounds bounds, double tolerance, const std::string& description,
                    const std::string& bounds_text) {
  declaration_.ranges.push_back(RangeSpec{RangeSpec::Target::kVariable, var.index, bounds,
                                          tolerance, description, bounds_text});
}

void Builder::range(ObservableId observable, Bounds bounds, double tolerance,
                    const std::string& description, const std::string& bounds_text) {
  declaration_.ranges.push_back(RangeSpec{RangeSpec::Target::kObservable, observable.index, bounds,
                                          tolerance, description, bounds_text});
}

ModeId Builder::incident_counter(const std::string& name, const std::string& description) {
  declaration_.modes.push_back(ModeSpec{name, 0.0, description, true});
  return ModeId{static_cast<int>(declaration_.modes.size()) - 1};
}

ZeroCrossingId Builder::zero_crossing(const std::string& name) {
  declaration_.zero_crossings.push_back(name);
  return ZeroCrossingId{static_cast<int>(declaration_.zero_crossings.size()) - 1};
}

void Builder::sample_period(double period, double offset) {
  if (!(period > 0.0)) throw std::logic_error("sample period must be > 0");
  declaration_.sample = SamplePeriod{period, offset};
}

double Builder::sampled(const std::string& period_description) {
  const double period = real("period", "s", std::nullopt, Bounds::positive(), period_description);
  const double offset = real("offset", "s", 0.0, Bounds::non_negative(), "first sample time");
  sample_period(period, offset);
  return period;
}

ObservedInputId Builder::observed_input(const std::string& name, const std::string& description) {
  if (declaration_.sample.period <= 0.0)
    throw std::logic_error("observed_input() needs a sample period declared first");
  text(name, std::nullopt, description);
  declaration_.observed_inputs.push_back(name);
  return ObservedInputId{static_cast<int>(declaration_.observed_inputs.size()) - 1};
}

void Builder::require(bool condition, const std::string& parameter, const std::string& message) {
  if (!condition && !reader_.describing()) reader_.fail(parameter, message);
}

// ---- construction (the registry is in registry.cpp) ----

std::unique_ptr<Component> construct_component(const ComponentType& type, ParameterReader& reader) {
  Declaration declaration;
  Builder builder(reader, declaration);
  std::unique_ptr<Component> component = type.create(builder);
  component->declaration_ = std::move(declaration);
  return component;
}

}  // namespace hpsim
