#pragma once
/// @file Component registries: type id → factory, one per interface. Registration is explicit
/// (`register_components(registry)` per module); there is no static-initialiser magic.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <concepts>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <typeindex>
#include <unordered_map>
#include <vector>

#include "droidlet/core/component.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"

namespace droidlet {

/// A component type the registry can build by itself: it derives from Base, has a Config with
/// `void load(ConfigReader&)`, and is constructible from (ComponentArgs, Config).
template <class T, class Base>
concept RegistrableComponent =
    std::derived_from<T, Base> && requires { typename T::Config; } &&
    std::constructible_from<T, const ComponentArgs&, typename T::Config> &&
    requires(typename T::Config c, ConfigReader& r) { c.load(r); };

/// Type id → factory for one interface `Base`.
template <class Base>
class Registry {
 public:
  /// Builds a component from its arguments and its (not yet validated) JSON config.
  using Factory =
      std::function<std::unique_ptr<Base>(const ComponentArgs&, const nlohmann::json& config)>;

  /// Name of the interface, used in error messages ("perception module").
  explicit Registry(std::string interface_name) : interface_(std::move(interface_name)) {}

  /// Registers a raw factory; throws LogicError if `type` is taken.
  void add(const std::string& type, Factory factory, ComponentInfo info = {}) {
    if (entries_.count(type)) throw LogicError(interface_ + " type '" + type + "' is registered twice");
    info.type = type;
    entries_.emplace(type, Entry{std::move(factory), std::move(info)});
  }

  /// Registers T, whose config is read strictly (unknown keys are errors).
  template <class T>
    requires RegistrableComponent<T, Base>
  void add(const std::string& type, std::string summary, std::vector<std::string> tags = {}) {
    ComponentInfo info{type, std::move(summary), std::move(tags), describe_config<typename T::Config>()};
    add(type,
        [](const ComponentArgs& args, const nlohmann::json& config) -> std::unique_ptr<Base> {
          auto c = load_config<typename T::Config>(config, args.json_path);
          return std::make_unique<T>(args, std::move(c));
        },
        std::move(info));
  }

  /// True when `type` is registered.
  bool contains(const std::string& type) const { return entries_.count(type) > 0; }

  /// Builds `type`; an unknown id throws ConfigError at `path` listing the known ids.
  std::unique_ptr<Base> create(const std::string& type, const ComponentArgs& args,
                               const nlohmann::json& config, const std::string& path) const {
    auto it = entries_.find(type);
    if (it == entries_.end()) {
      std::string known;
      for (const auto& [k, _] : entries_) known += (known.empty() ? "" : ", ") + k;
      throw ConfigError(path, "unknown " + interface_ + " type '" + type + "'; known types: " +
                                  (known.empty() ? "(none registered)" : known));
    }
    auto made = it->second.factory(args, config);
    if (!made) throw LogicError("factory for '" + type + "' returned nothing");
    return made;
  }

  /// Every registered type with its summary and default config, sorted by id.
  std::vector<ComponentInfo> describe() const {
    std::vector<ComponentInfo> out;
    for (const auto& [_, e] : entries_) out.push_back(e.info);
    return out;
  }

  /// The registered ids, sorted.
  std::vector<std::string> types() const {
    std::vector<std::string> out;
    for (const auto& [k, _] : entries_) out.push_back(k);
    return out;
  }

  /// Name of the interface this registry builds.
  const std::string& interface_name() const noexcept { return interface_; }

 private:
  struct Entry {
    Factory factory;
    ComponentInfo info;
  };
  std::string interface_;
  std::map<std::string, Entry> entries_;
};

/// One Registry per interface, looked up by the interface type. Each module adds its types with
/// its own `register_components(ComponentRegistry&)`.
class ComponentRegistry {
 public:
  /// The registry for interface `Base`, created on first use. `name` is used in messages the
  /// first time; later calls may omit it.
  template <class Base>
  Registry<Base>& of(const std::string& name = "") {
    auto key = std::type_index(typeid(Base));
    auto it = registries_.find(key);
    if (it == registries_.end()) {
      auto reg = std::make_shared<Registry<Base>>(name.empty() ? typeid(Base).name() : name);
      it = registries_.emplace(key, reg).first;
    }
    return *std::static_pointer_cast<Registry<Base>>(it->second);
  }

  /// The registry for `Base`; throws LogicError if nothing was ever registered for it.
  template <class Base>
  const Registry<Base>& of() const {
    auto it = registries_.find(std::type_index(typeid(Base)));
    if (it == registries_.end())
      throw LogicError(std::string("no registry for interface ") + typeid(Base).name());
    return *std::static_pointer_cast<Registry<Base>>(it->second);
  }

  /// True when a registry for `Base` exists.
  template <class Base>
  bool has() const {
    return registries_.count(std::type_index(typeid(Base))) > 0;
  }

  /// A registry with the core library's built-ins (runtime, dialogue, memory, nlu; defined by
  /// the runtime module); a component adds its own with `<module>::register_components(r)`.
  static ComponentRegistry with_builtins();

 private:
  std::unordered_map<std::type_index, std::shared_ptr<void>> registries_;
};

/// Glob match with `*` (any run) and `?` (one character), used by substitutions.
bool glob_match(const std::string& pattern, const std::string& text);

/// Applies a `substitutions` map (glob on type id → replacement type id) to `type`; the first
/// matching pattern in key order wins; returns `type` unchanged when none matches.
std::string substitute_type(const nlohmann::json& substitutions, const std::string& type);

}  // namespace droidlet
