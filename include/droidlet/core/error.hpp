#pragma once
/// @file Exceptions for misuse and bad configuration. Expected outcomes use Result<T> instead.

#include <stdexcept>
#include <string>

namespace droidlet {

/// Base of every exception the library throws; catch this to catch them all.
class Error : public std::runtime_error {
 public:
  /// Wraps a message that already names the component and, for configuration, the JSON path.
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// A configuration (agent JSON, scenario, component config) is wrong; the message names the
/// JSON path, e.g. `perception[1].config.threshold: unknown key`.
class ConfigError : public Error {
 public:
  /// `path` is the JSON path of the offending value ("" for the document itself).
  ConfigError(const std::string& path, const std::string& message)
      : Error(path.empty() ? message : path + ": " + message), path_(path) {}
  /// The JSON path of the value that is wrong.
  const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
};

/// The API was used in a way it does not allow (a bug in the calling code).
class LogicError : public Error {
 public:
  using Error::Error;
};

/// A named thing (component id, memory node, model file) does not exist.
class NotFoundError : public Error {
 public:
  using Error::Error;
};

/// Input text or data (a logical form, an image, a request) could not be read.
class ParseError : public Error {
 public:
  using Error::Error;
};

/// A user hook (task, dialogue object, perception module, mover) threw; carries its name.
class ComponentError : public Error {
 public:
  /// `component` is the component's instance name, `what` the original message.
  ComponentError(const std::string& component, const std::string& what)
      : Error(component + ": " + what), component_(component) {}
  /// The instance name of the component that failed.
  const std::string& component() const noexcept { return component_; }

 private:
  std::string component_;
};

}  // namespace droidlet
