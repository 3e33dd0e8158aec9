#pragma once
// dynamic_reconfigure's Config message as parameter values (ParamValues),
// and back, so that a live change goes through the same loader and the same
// validation as the parameters a node starts with.

#include <dynamic_reconfigure/Config.h>

#include <string>
#include <vector>

#include "tag_amcl/ros/param_reader.h"

namespace tag_amcl {

// Every parameter of the message, by name.
ParamValues ConfigMessageValues(const dynamic_reconfigure::Config& config);

// `layout` with each of its parameters set from `values` where they hold it
// (converted to the layout's type: an int for an int parameter, ...).
dynamic_reconfigure::Config ConfigMessageFrom(const ParamValues& values, const dynamic_reconfigure::Config& layout);

// `values` with every parameter of `config` replaced by the message's.
ParamValues Overlay(ParamValues values, const dynamic_reconfigure::Config& config);

// "name: before -> after" for every key of `after` whose value differs in `before`.
std::vector<std::string> ChangedValues(const ParamValues& before, const ParamValues& after);

std::string ToText(const ParamValue& value);

}  // namespace tag_amcl
