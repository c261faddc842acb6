// The key functions of the error classes (core/error.hpp): their vtables and type_info are
// emitted here, in the core library, which outlives every plugin.
#include "poegrasp/core/error.hpp"

namespace poegrasp {

Error::~Error() = default;
InputError::~InputError() = default;
ConfigError::~ConfigError() = default;
PluginError::~PluginError() = default;
InternalError::~InternalError() = default;

}  // namespace poegrasp
