// What a plugin exports per component (through POEGRASP_EXPORT_COMPONENT, plugin/export.hpp).
// The host reads it only after the library's ABI stamp matched.
#pragma once
#include <memory>

#include "poegrasp/core/component.hpp"

namespace poegrasp {
class Params;
class ParamSchema;
class BuildContext;
}  // namespace poegrasp

#define POEGRASP_COMPONENT_DESCRIPTOR_VERSION 1
/// Prefix of the exported symbol of each component: poegrasp_component__<id>.
#define POEGRASP_COMPONENT_SYMBOL_PREFIX "poegrasp_component__"
#define POEGRASP_ABI_STAMP_SYMBOL "poegrasp_abi_stamp"

namespace poegrasp::plugin {

using SchemaFn = ParamSchema (*)();
using MakeFn = std::shared_ptr<Component> (*)(const Params&, BuildContext&);

struct ComponentDescriptor {
  int version;              ///< POEGRASP_COMPONENT_DESCRIPTOR_VERSION
  const char* id;
  ComponentKind kind;
  const char* description;  ///< one line
  SchemaFn schema;
  MakeFn make;
};

}  // namespace poegrasp::plugin
