// Authoring a plugin: include this header in the plugin's sources (never in the host) and export
// each component with one macro at global scope:
//
//   static poegrasp::ParamSchema mySchema();
//   static std::shared_ptr<poegrasp::Component> myMake(const poegrasp::Params&, poegrasp::BuildContext&);
//   POEGRASP_EXPORT_COMPONENT(my_id, poegrasp::ComponentKind::Expert, "one-line description",
//                             mySchema, myMake);
//
// The id must be a C identifier, unique over all plugins. Including this header also exports the
// library's ABI stamp (weak symbol: once per library however many sources include it). Build the
// library with poegrasp_add_plugin() (plugins/PoegraspPlugin.cmake). See docs/plugins.md.
#pragma once
#include <boost/dll/alias.hpp>
#include <memory>

#include "poegrasp/config/graph.hpp"
#include "poegrasp/config/params.hpp"
#include "poegrasp/core/component.hpp"
#include "poegrasp/plugin/abi.hpp"
#include "poegrasp/plugin/descriptor.hpp"

// The stamp: inline (one per library), exported by address through a weak extern "C" alias in the
// "poegrasp" section, so that the host can read it before it trusts anything else in the library.
namespace poegrasp_plugin_detail {
inline const PoegraspAbiStamp abi_stamp = POEGRASP_ABI_STAMP_INIT;
}
BOOST_DLL_ALIAS_SECTIONED(poegrasp_plugin_detail::abi_stamp, poegrasp_abi_stamp, poegrasp)

#define POEGRASP_EXPORT_COMPONENT(ID, KIND, DESCRIPTION, SCHEMA_FN, MAKE_FN)                     \
  namespace poegrasp_plugin_detail {                                                            \
  const ::poegrasp::plugin::ComponentDescriptor descriptor_##ID{                                \
      POEGRASP_COMPONENT_DESCRIPTOR_VERSION, #ID, KIND, DESCRIPTION, &SCHEMA_FN, &MAKE_FN};     \
  }                                                                                             \
  BOOST_DLL_ALIAS_SECTIONED(poegrasp_plugin_detail::descriptor_##ID,                            \
                            poegrasp_component__##ID, poegrasp)
