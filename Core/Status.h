// PointMorph Core: error reporting without exceptions crossing the library boundary.
#pragma once

#include <string>
#include <utility>

namespace pointmorph
{

/// Result of a Core call: ok, or an error message that names what is wrong and how to fix it.
/// The VTK filter prints the message with vtkErrorMacro; Core itself never aborts.
struct Status
{
  enum class Code
  {
    Ok,
    InvalidInput,
    NumericalFailure,
    Cancelled
  };
  Code code = Code::Ok;
  std::string message;

  static Status success() { return {}; }
  static Status invalid(std::string m) { return { Code::InvalidInput, std::move(m) }; }
  static Status numerical(std::string m) { return { Code::NumericalFailure, std::move(m) }; }
  static Status cancelled() { return { Code::Cancelled, "cancelled by the user" }; }
  bool ok() const { return code == Code::Ok; }
  explicit operator bool() const { return ok(); }
};

} // namespace pointmorph
