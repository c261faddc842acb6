// Tiny component interfaces implemented by the test plugins (tests/plugin/plugins). They stand in
// for the real families (Expert, Hand, ...) so that the host and the config graph are tested
// without depending on any real plugin.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "poegrasp/core/component.hpp"

namespace poegrasp::test {

class Greeter : public Component {
 public:
  virtual std::string greet() const = 0;
};

class Counter : public Component {
 public:
  virtual int count() const = 0;
};

class Pair : public Component {
 public:
  virtual std::shared_ptr<const Greeter> first() const = 0;
  virtual std::shared_ptr<const Counter> hand() const = 0;  ///< nullptr if unset
  virtual std::vector<std::shared_ptr<const Component>> others() const = 0;
};

}  // namespace poegrasp::test
