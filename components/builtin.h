#pragma once
// One registration function per built-in component type, each defined in that component's .cc.
namespace drillbond::components {
void register_builtin_components();  // components/registry.cc
}
