// Human-readable descriptions of component types: `hpsim describe` and the component
// reference in docs/components.md are both made here, so they cannot drift apart.
#pragma once

#include <string>

#include "framework/core/registry.hpp"

namespace hpsim {

// The declaration of `type` with default parameters (required ones as placeholders).
Declaration declaration_of(const ComponentType& type);

// The first sentence of a description, its wrapped lines joined: what `hpsim list` shows.
// It ends at the first ". " or "." that ends the first paragraph (a blank line or an
// indented formula line ends the paragraph).
std::string first_sentence(const std::string& description);

std::string describe_text(const ComponentType& type);
std::string describe_markdown(const ComponentType& type);
// The component reference: every built-in type (plugins document themselves).
std::string component_reference_markdown();

}  // namespace hpsim
