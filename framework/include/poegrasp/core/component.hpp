// The common base of everything a plugin makes (experts, optimisers, hands, hand drivers).
// A configured component is immutable: its const methods are safe to call from many threads;
// scratch memory lives in a workspace the component creates (Pinocchio's Model/Data split).
#pragma once
#include <string>

namespace poegrasp {

/// The plugin families. Each has an interface in framework/include/poegrasp/<family>.
enum class ComponentKind { Expert, Optimiser, Hand, HandDriver, Planner };

inline const char* toString(ComponentKind k) {
  switch (k) {
    case ComponentKind::Expert: return "expert";
    case ComponentKind::Optimiser: return "optimiser";
    case ComponentKind::Hand: return "hand";
    case ComponentKind::HandDriver: return "hand_driver";
    case ComponentKind::Planner: return "planner";
  }
  return "unknown";
}

class Component {
 public:
  virtual ~Component() = default;
  virtual ComponentKind kind() const = 0;
};

}  // namespace poegrasp
